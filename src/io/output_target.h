#pragma once
// A file a command will write (-o, --export, --export-lp, each file of
// generate's --dir), checked when the command starts, before any work, and
// written at the end, atomically. Every command writes through this one
// class, so every output keeps the same guarantees (docs/RELIABILITY.md):
//
//  - an empty name is refused; "-" means stdout, where the option allows it,
//    and is the only way to stdout;
//  - a symbolic link is written through: the link stays a link and the file
//    it points to is replaced (temp file + rename in that file's directory);
//  - an existing target that is not a regular file (a directory, FIFO,
//    device such as /dev/null, socket, or a process's descriptor such as
//    /dev/stdout) is refused;
//  - a target that is one of the command's input files (the same device and
//    inode: the same name, another relative path, a hard or symbolic link)
//    is refused: nctd never overwrites its input;
//  - the directory must exist and be writable.
//
// Every error is an InputError naming the option ("-o: ..."). The checks run
// when the target is made and again just before it is written, because a
// long solve leaves time for the file system to change.
#include <filesystem>
#include <string>
#include <vector>

#include "io/files.h"

namespace nctd::io {

class OutputTarget {
 public:
  enum class Stdout { Allowed, Refused };

  // option names the flag in messages ("-o"); path is as the user gave it;
  // inputs are the files the command reads (empty names are skipped).
  OutputTarget(std::string option, std::string path, std::vector<std::string> inputs = {},
               Stdout stdout_use = Stdout::Allowed);

  const std::string& option() const { return option_; }
  const std::string& path() const { return path_; }  // as given
  bool is_stdout() const { return to_stdout_; }
  // The file written: path with its symbolic links resolved (empty for stdout).
  const std::filesystem::path& file() const { return file_; }

  // Writes text to stdout, or atomically to file().
  void write(const std::string& text) const;
  // A temporary file beside file() for writers that need a file name;
  // commit() puts it in place. InternalError for stdout.
  StagedFile stage() const;

  // Whether both name the same file (after links; stdout never collides).
  bool same_file_as(const OutputTarget& other) const;

 private:
  // Resolves the file path_ names and checks every rule against the file
  // system as it is now; throws InputError(option_, ...).
  std::filesystem::path checked_file() const;

  std::string option_, path_;
  std::vector<std::string> inputs_;
  bool to_stdout_ = false;
  std::filesystem::path file_;
};

// InputError naming the later option when two targets are the same file
// (e.g. -o and --export-lp both model.lp).
void require_distinct(const std::vector<const OutputTarget*>& targets);

// generate --dir: creates the directory if needed (and its parents), then
// checks that it is a writable directory. InputError naming option.
void prepare_output_directory(const std::string& option, const std::string& dir);

}  // namespace nctd::io
