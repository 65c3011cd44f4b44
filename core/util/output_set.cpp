#include "core/util/output_set.h"

#include <stdexcept>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"

namespace fslab {
namespace fs = std::filesystem;

namespace {

// The same file: one inode (hard links, symlinks, "./x" and "x"), or, for a file that does
// not exist yet, the same path once "." , ".." and symlinked folders are resolved.
bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec)) return true;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

// How messages name an output: "--out PATH", or PATH alone for one without an option
// (the app's exports).
std::string named(const OutputSet::Output& o) { return (o.option.empty() ? "" : o.option + " ") + o.path.string(); }

std::string problemOf(const OutputSet::Output& o) {
  return o.folder ? outputFolderProblem(o.path) : outputPathProblem(o.path);
}

void replaceAll(std::string* text, const std::string& from, const std::string& to) {
  for (std::size_t at = text->find(from); at != std::string::npos; at = text->find(from, at + to.size()))
    text->replace(at, from.size(), to);
}

// Moves the staged folder's files into `target`: the staged folder itself when there is
// no target yet (after making its missing parents), else file by file (an existing
// folder keeps its other files).
void moveFolderInto(const fs::path& staged, const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target, ec))) {
    fs::create_directories(folderOf(target), ec);
    if (ec) throw InputError(target.string() + ": cannot create folder: " + ec.message());
    renameOver(staged, target);
    return;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(staged)) {
    const fs::path dest = target / e.path().filename();
    if (e.is_directory() && !e.is_symlink()) moveFolderInto(e.path(), dest);
    else renameOver(e.path(), dest);
  }
  fs::remove(staged, ec);
}

}  // namespace

OutputSet::OutputSet(std::vector<Output> outputs, const std::vector<fs::path>& inputs) {
  for (Output& o : outputs) {
    // "demo/" is the folder "demo"; a file output with a slash is refused by its check.
    if (o.folder && !o.path.empty() && !o.path.has_filename()) o.path = o.path.parent_path();
    if (!o.path.empty()) {
      const std::string where = named(o) + ": ";
      if (const std::string problem = problemOf(o); !problem.empty()) throw InputError(where + problem);
      for (const fs::path& in : inputs) {
        if (!in.empty() && sameFile(o.path, in))
          throw InputError(where + "is the input " + in.string() + "; an output never replaces an input");
      }
      for (const Entry& e : entries_) {
        if (!e.output.path.empty() && sameFile(o.path, e.output.path))
          throw InputError(where + "is also " + e.output.option + "'s path; each output needs a path of its own");
      }
    }
    entries_.push_back({std::move(o), {}});
  }
}

OutputSet::~OutputSet() {
  for (const Entry& e : entries_) {
    std::error_code ignored;
    if (!e.staged.empty()) fs::remove_all(e.staged, ignored);
  }
}

std::size_t OutputSet::index(const std::string& option) const {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].output.option == option) return i;
  throw std::logic_error("OutputSet: " + option + " was not declared");
}

bool OutputSet::wanted(const std::string& option) const { return !entries_[index(option)].output.path.empty(); }

const fs::path& OutputSet::path(const std::string& option) const { return entries_[index(option)].output.path; }

void OutputSet::write(const std::string& option, const std::function<void(const fs::path& tmp)>& write) {
  this->write(std::vector<std::string>{option}, [&](const std::vector<fs::path>& tmps) { write(tmps[0]); });
}

void OutputSet::write(const std::vector<std::string>& options,
                      const std::function<void(const std::vector<fs::path>& tmps)>& write) {
  std::vector<Entry*> group;
  for (const std::string& option : options) group.push_back(&entries_[index(option)]);
  std::size_t wanted = 0;
  for (const Entry* e : group) wanted += !e->output.path.empty();
  if (wanted == 0) return;
  if (wanted != group.size()) throw std::logic_error("OutputSet: " + options[0] + "'s outputs asked for in part");
  for (const Entry* e : group)
    if (!e->staged.empty()) throw std::logic_error("OutputSet: " + e->output.option + " written twice");
  const auto discard = [&group] {
    for (Entry* e : group) {
      std::error_code ignored;
      if (!e->staged.empty()) fs::remove_all(e->staged, ignored);
      e->staged.clear();
    }
  };
  std::vector<fs::path> tmps;
  try {
    for (Entry* e : group) {
      // A new folder's missing parents are made only by commit: it is staged in the
      // nearest folder that exists.
      const fs::path beside =
          e->output.folder ? nearestExisting(folderOf(e->output.path)) / e->output.path.filename() : e->output.path;
      removeStaleTemporaries(folderOf(beside));
      e->staged = createTemporaryBeside(beside, e->output.folder);
      tmps.push_back(e->staged);
    }
    write(tmps);
  } catch (const InputError& error) {
    std::string message = error.what();
    for (const Entry* e : group)
      if (!e->staged.empty()) replaceAll(&message, e->staged.string(), e->output.path.string());
    discard();
    throw InputError(message);
  } catch (...) {
    discard();
    throw;
  }
}

void OutputSet::write(const std::string& option, std::string_view contents) {
  write(option, [&](const fs::path& tmp) { writeFileAtomic(tmp, contents); });
}

void OutputSet::commit() {
  for (const Entry& e : entries_) {
    if (!e.output.path.empty() && e.staged.empty())
      throw std::logic_error(e.output.option + " " + e.output.path.string() + ": asked for but never written");
  }
  // Every target is checked again before the first rename: one that changed kind during
  // the run stops the commit before anything moved.
  for (const Entry& e : entries_) {
    if (e.staged.empty()) continue;
    if (const std::string problem = problemOf(e.output); !problem.empty())
      throw InputError(named(e.output) + ": " + problem);
  }
  for (Entry& e : entries_) {
    if (e.staged.empty()) continue;
    if (e.output.folder) moveFolderInto(e.staged, e.output.path);
    else renameOver(e.staged, e.output.path);
    e.staged.clear();
  }
}

}  // namespace fslab
