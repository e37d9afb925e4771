#pragma once
// Whole-file text I/O with errors a user can act on.
#include <string>

#include "core/errors.h"

namespace nctd::io {

// The file's contents; InputError naming the file when it cannot be read.
std::string read_text_file(const std::string& path);

// Writes to a temporary file in the same directory, then renames it over
// path, so a failure never leaves a half-written file behind. InputError
// naming the file when the directory is not writable (or the write fails).
void write_text_file_atomic(const std::string& path, const std::string& text);

// The same error with the file it came from added to the rule, keeping
// path() the JSON path ("users[3].pickup: ... (in day.json)"); an error with
// no JSON path gets the file as its path ("day.json: malformed JSON ...").
InputError in_file(const InputError& error, const std::string& file);

}  // namespace nctd::io
