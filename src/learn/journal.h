#pragma once
// The journal of a labelling run, `<output>.partial`: the header line, then
// one record line per finished label in the order they finished. Each line
// goes to the file in one write and is flushed to disk before the run moves
// on, so a crash or a kill loses at most the line being written, which the
// next run drops (a line without its newline). The finished set is
// assembled from it, in index order, without holding the records in memory.
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "io/files.h"
#include "learn/label_set.h"

namespace nctd::learn {

class LabelJournal {
 public:
  // Opens the journal at path for a run with `header` over `indices`:
  // creates it (with the header line) when absent, empty or holding only a
  // torn header line; else keeps its complete records and calls on_kept for
  // each (which may throw to refuse one). InputError (exit 2) when the file
  // is not a journal, its header differs from `header` (naming the field),
  // or a complete line is damaged, off the run's indices or repeated
  // (naming the line).
  LabelJournal(std::string path, const LabelSetHeader& header, const std::vector<int>& indices,
               const std::function<void(const LabelRecord&)>& on_kept);
  ~LabelJournal();
  LabelJournal(const LabelJournal&) = delete;
  LabelJournal& operator=(const LabelJournal&) = delete;

  const std::string& path() const { return path_; }
  bool has(int index) const;
  int records() const;

  // Appends one record line (record_line's text) and flushes it to disk.
  // Thread-safe. InputError naming the journal when the write fails.
  void append(int index, const std::string& line);

  // Writes header_text, then every index's line in the order given, into out.
  // InternalError when an index has no line.
  void copy_in_order(const std::string& header_text, const std::vector<int>& indices, io::StagedFile& out) const;

  // Closes and deletes the file (once the finished set is in place).
  void remove();

 private:
  struct Line {
    uint64_t offset = 0;
    size_t length = 0;  // with the newline
  };
  void create(const LabelSetHeader& header);
  void write_all(const std::string& text);

  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
  std::map<int, Line> lines_;
  mutable std::mutex mutex_;
};

}  // namespace nctd::learn
