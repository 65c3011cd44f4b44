// The limits every reader holds input to, in one place (docs/formats.md, "Limits"). Each
// is checked before the memory or the time it bounds is spent — a file's size before it
// is read, an image's size from its header before it is decoded, a grid's cells from its
// parameters before it is allocated — and refused with an InputError (exit 2) that names
// the file or key, the value and the limit. They are far above what a real rig, scene or
// recording needs, and far below what exhausts a desktop's memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace fslab::limits {

// --- files read whole into memory
inline constexpr std::uintmax_t kMaxTextFileBytes = 64ull << 20;  // JSON, YAML, XML, OCamCalib .txt
inline constexpr std::uintmax_t kMaxCsvFileBytes = 256ull << 20;  // a recording's frames.csv
inline constexpr std::uintmax_t kMaxImageFileBytes = 1ull << 30;  // an encoded image
// Objects and arrays nested deeper than this are refused while parsing, before a tree that
// deep exists (copying or freeing one recurses once per level).
inline constexpr int kMaxJsonDepth = 256;

// --- images (files, rig image_size, imported calibrations, synthetic scenes)
inline constexpr int kMaxImageSide = 32768;                   // px, width or height
inline constexpr std::int64_t kMaxImagePixels = 100'000'000;  // width * height
// Rectified images (floor, objects): px a side.
inline constexpr int kMaxRectifiedSide = 20000;
// Matching window of the floor and objects matchers: px a side.
inline constexpr int kMaxPatchSize = 255;

// --- grids on the base plane: the floor's height map, the objects' background and footprint
inline constexpr std::int64_t kMaxGridCells = 16'777'216;  // 4096 x 4096

// --- an opencv-matrix in a FileStorage file (calibrations, corner files): rows x cols x
// channels, checked before OpenCV allocates it
inline constexpr std::int64_t kMaxMatrixValues = 16'777'216;

// --- numbers in parameter files
inline constexpr double kMaxAngleDeg = 360.0;      // |angle| of a heading or a rotation
inline constexpr double kMaxDistanceM = 10000.0;   // |coordinate| or length in metres
// Frame indices of a recording (and of observations' frames): 0 .. this.
inline constexpr std::int64_t kMaxFrameIndex = 999'999'999'999'999;  // 15 digits

// Throws InputError("<what>: <w>x<h> px ...") unless 1 <= w, h <= kMaxImageSide and
// w * h <= kMaxImagePixels. `w`, `h` as read (a double from a text file, before it is
// narrowed to int); non-integral values are refused too.
void checkImageSize(double width, double height, const std::string& what);

// InputError "<path>: N bytes, more than the limit of M bytes" for a regular file larger
// than `max_bytes`, checked before a reader loads it whole. Anything else (no file, not
// a regular file) passes: reading it says what is wrong.
void checkFileSize(const std::filesystem::path& path, std::uintmax_t max_bytes);

// "<n> cells" text for messages, e.g. "51200000".
std::string countText(double n);

}  // namespace fslab::limits
