#include "learn/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>

#include "core/errors.h"
#include "io/json_text.h"

namespace nctd::learn {

namespace {

std::string os_error() { return std::strerror(errno); }

}  // namespace

LabelJournal::LabelJournal(std::string path, const LabelSetHeader& header, const std::vector<int>& indices,
                           const std::function<void(const LabelRecord&)>& on_kept)
    : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) {
    create(header);
    return;
  }
  const std::set<int> wanted(indices.begin(), indices.end());
  std::string text;
  uint64_t offset = 0, kept_end = 0;
  size_t line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    const bool terminated = !in.eof();
    const uint64_t length = text.size() + (terminated ? 1 : 0);
    if (!terminated) break;  // torn by a crash mid-write: dropped below
    const std::string where = path_ + " line " + std::to_string(line_no);
    try {
      const nlohmann::json j = io::parse_json_text(text);
      if (line_no == 1) {
        const LabelSetHeader there = parse_header(j);
        if (const auto d = header_difference(header, there, false))
          throw InputError(path_, "this journal was made with other settings: " + d->field + " is " + d->there +
                                      " there, " + d->here +
                                      " in this run; remove the journal to start over, or rerun with the settings "
                                      "it was made with");
      } else {
        const LabelRecord r = parse_record(j);
        if (!wanted.count(r.index)) throw InputError("index", std::to_string(r.index) + " is not an index of this run");
        if (lines_.count(r.index))
          throw InputError("index", std::to_string(r.index) + " is recorded twice (first at offset " +
                                        std::to_string(lines_[r.index].offset) + ")");
        on_kept(r);
        lines_[r.index] = {offset, static_cast<size_t>(length)};
      }
    } catch (const InputError& e) {
      if (e.path() == path_) throw;
      throw InputError(
          where, std::string(e.what()) + (line_no == 1 ? " (not a label journal: remove it, or use another -o)"
                                                       : " (the journal is damaged: remove this line, or the whole "
                                                         "journal, to continue)"));
    }
    offset += length;
    kept_end = offset;
  }
  in.close();
  if (kept_end == 0) {  // empty, or only a torn header: nothing to keep
    create(header);
    return;
  }
  fd_ = ::open(path_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path_, "cannot open the journal for appending: " + os_error());
  if (::ftruncate(fd_, static_cast<off_t>(kept_end)) != 0)  // drop a torn last line
    throw InputError(path_, "cannot drop the journal's torn last line: " + os_error());
  size_ = kept_end;
}

LabelJournal::~LabelJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void LabelJournal::create(const LabelSetHeader& header) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_, "cannot create the journal: " + os_error());
  write_all(header_line(header));
}

void LabelJournal::write_all(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path_, "cannot write the journal: " + os_error());
    done += static_cast<size_t>(n);
  }
  if (::fdatasync(fd_) != 0) throw InputError(path_, "cannot flush the journal: " + os_error());
  size_ += text.size();
}

bool LabelJournal::has(int index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lines_.count(index) != 0;
}

int LabelJournal::records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(lines_.size());
}

void LabelJournal::append(int index, const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t offset = size_;
  write_all(line);
  lines_[index] = {offset, line.size()};
}

void LabelJournal::copy_in_order(const std::string& header_text, const std::vector<int>& indices,
                                 io::StagedFile& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out.write(header_text);
  std::string buffer;
  for (int index : indices) {
    const auto it = lines_.find(index);
    if (it == lines_.end()) throw InternalError("journal " + path_ + " has no record " + std::to_string(index));
    buffer.resize(it->second.length);
    size_t done = 0;
    while (done < buffer.size()) {
      const ssize_t n =
          ::pread(fd_, buffer.data() + done, buffer.size() - done, static_cast<off_t>(it->second.offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw InputError(path_, "cannot read the journal back: " + os_error());
      done += static_cast<size_t>(n);
    }
    out.write(buffer);
  }
}

void LabelJournal::remove() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace nctd::learn
