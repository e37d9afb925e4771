#pragma once
// Whole-file text I/O with errors a user can act on.
#include <sys/types.h>

#include <cstdint>
#include <string>

#include "core/errors.h"

namespace nctd::io {

// The most bytes read_text_file reads from one file: the environment
// variable NCTD_MAX_INPUT_BYTES (a positive whole number of bytes) if set,
// else limits::kDefaultMaxInputBytes (256 MiB). InputError naming the
// variable when it is set but not such a number.
uint64_t max_input_bytes();

// The file's contents. InputError naming the file when it cannot be read,
// when it is not a regular file (a directory, FIFO, device or socket: such
// "files" can block or never end, e.g. /dev/zero), or when it is larger than
// max_input_bytes().
std::string read_text_file(const std::string& path);

// "a regular file", "a directory", "a FIFO (named pipe)", "a character
// device", ... for a st_mode; for messages.
std::string file_type_words(mode_t mode);

// A temporary file beside `target` (same directory, so the final rename is
// atomic) that replaces target in one step on commit(), or is removed if
// never committed (an error, an exception). An existing target's permission
// bits are kept. Writers that need a file name (CBC's MPS and LP writers)
// write to temp_path(); others call write().
class StagedFile {
 public:
  // InputError naming target when the directory is not writable.
  explicit StagedFile(std::string target);
  ~StagedFile();
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&&) = delete;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return temp_; }

  // Appends text to the temporary file; InputError naming target on failure.
  void write(const std::string& text);
  // Flushes the temporary file to disk and renames it over target.
  void commit();

 private:
  std::string target_, temp_;
  int fd_ = -1;
  bool done_ = false;  // committed or moved from: nothing to clean up
};

// Writes to a temporary file in the same directory, then renames it over
// path, so a failure never leaves a half-written file behind. InputError
// naming the file when the directory is not writable (or the write fails).
void write_text_file_atomic(const std::string& path, const std::string& text);

// The same error with the file it came from added to the rule, keeping
// path() the JSON path ("users[3].pickup: ... (in day.json)"); an error with
// no JSON path gets the file as its path ("day.json: malformed JSON ...").
InputError in_file(const InputError& error, const std::string& file);

}  // namespace nctd::io
