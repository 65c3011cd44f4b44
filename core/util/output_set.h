// The outputs of one run (docs/formats.md, "Command line"): nothing is written unless the
// run succeeds. Every output is declared and checked before anything is read or computed;
// each is written to a temporary file beside its target while the run goes on; all are
// renamed over their targets only once every one was written. A run that fails (an
// exception, so the set is destroyed before commit) leaves no output and removes its
// temporary files.
//
//   OutputSet outputs({{"--out", a.out}, {"--report", a.report}}, {a.rig, a.left, a.right});
//   ...read and compute...
//   outputs.write("--out", csv);
//   outputs.write("--points-out", [&](const std::filesystem::path& tmp) { writePly(tmp, cloud); });
//   outputs.commit();
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace fslab {

class OutputSet {
 public:
  struct Output {
    std::string option;          // how messages name it: "--out" ("": by its path alone)
    std::filesystem::path path;  // empty: not asked for
    bool folder = false;         // a folder of files (fslab-cli synth), else one file
  };

  // Checks every output asked for and throws InputError "<option> <path>: <problem>"
  // when one cannot be written: outputPathProblem / outputFolderProblem
  // (core/util/file_checks.h), two outputs on one path, or an output that is the same
  // file as one of `inputs` (empty paths are skipped).
  OutputSet(std::vector<Output> outputs, const std::vector<std::filesystem::path>& inputs);
  // Removes every staged temporary unless commit() succeeded.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Whether `option` was asked for (declared with a path).
  bool wanted(const std::string& option) const;
  // Its target ("" when not asked for).
  const std::filesystem::path& path(const std::string& option) const;

  // Stages `option`'s output: `write(tmp)` writes the whole file (for a folder output:
  // the folder's files) at `tmp`, a temporary path beside the target that keeps its
  // extension. A no-op when `option` was not asked for. If `write` throws, its temporary
  // is removed and the exception propagates, with the temporary's name in an InputError
  // message replaced by the target's.
  void write(const std::string& option, const std::function<void(const std::filesystem::path& tmp)>& write);
  void write(const std::string& option, std::string_view contents);
  // Stages several outputs that one writer makes together (a file and its companions: a
  // raster's PNG and its YAML): `write(tmps)` gets one temporary per option, in order.
  // The options are all asked for or none (then a no-op); if `write` throws, every one of
  // its temporaries is removed, and their names in an InputError message are replaced by
  // their targets'.
  void write(const std::vector<std::string>& options,
             const std::function<void(const std::vector<std::filesystem::path>& tmps)>& write);

  // Renames every staged output over its target (a folder output's files into the
  // folder), in the order declared. Throws std::logic_error if an output asked for was
  // not written, InputError if a target changed kind during the run (nothing renamed).
  void commit();

 private:
  struct Entry {
    Output output;
    std::filesystem::path staged;  // empty until written
  };
  std::size_t index(const std::string& option) const;

  std::vector<Entry> entries_;
};

}  // namespace fslab
