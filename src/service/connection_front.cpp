#include "service/connection_front.h"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace nctd::service {

namespace {

using Clock = ClientConnection::Clock;
using Connection = std::unique_ptr<ClientConnection>;

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

size_t header_block_end(const std::string& bytes) {
  // httplib reads the request line, then header lines until one that is exactly CRLF (a line ending in a
  // bare LF is skipped there, not an end). A blank request line is refused at once: it is a block of its own.
  if (bytes.rfind("\r\n", 0) == 0) return 2;
  if (bytes.rfind("\n", 0) == 0) return 1;
  const size_t at = bytes.find("\n\r\n");
  return at == std::string::npos ? std::string::npos : at + 3;
}

BodyAnnounced body_announced(const std::string& header_block) {
  BodyAnnounced out;
  const std::string method = header_block.substr(0, header_block.find(' '));
  bool length_seen = false, chunked = false, expect = false, nonzero = false;
  size_t at = header_block.find('\n');
  while (at != std::string::npos && at + 1 < header_block.size()) {
    const size_t next = header_block.find('\n', at + 1);
    const std::string line = header_block.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    const size_t colon = line.find(':');
    if (colon != std::string::npos) {
      const std::string name = lower(line.substr(0, colon));  // httplib does not trim a name
      const std::string value = trimmed(line.substr(colon + 1));
      if (name == "transfer-encoding") chunked = true;
      if (name == "expect") expect = true;
      if (name == "content-length") {
        nonzero = nonzero || value != "0";
        if (!length_seen && !value.empty() && value.size() <= 18 &&
            value.find_first_not_of("0123456789") == std::string::npos) {
          out.length = std::stoull(value);
          out.declared = value;
        } else {
          out.length = 0;
          out.declared.clear();  // two lengths, or one that is not a number: the lane's parser answers
        }
        length_seen = true;
      }
    }
    at = next;
  }
  const bool reads_body =
      method == "POST" || method == "PUT" || method == "PATCH" || method == "PRI" || method == "DELETE";
  out.none = !reads_body;
  out.has_length = reads_body && !out.declared.empty() && !chunked && !expect;
  return out;
}

// A fixed set of threads serving the connections handed to it, in order.
class Lane {
 public:
  using Work = std::function<void(Connection)>;
  Lane(int threads, Work work) : work_(std::move(work)) {
    for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { loop(); });
  }
  ~Lane() { stop(); }
  void push(Connection c) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(c));
      count();
    }
    ready_.notify_one();
  }
  // Requests waiting because every thread is busy (not those an idle thread is about to take: a burst of
  // arrivals is faster than a thread's wake-up).
  size_t backlog() const { return backlog_.load(); }
  // Serves what is queued, then ends the threads.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }

 private:
  void loop() {
    for (;;) {
      Connection c;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ++idle_;
        count();
        ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        --idle_;
        if (queue_.empty()) {
          count();
          return;
        }
        c = std::move(queue_.front());
        queue_.pop_front();
        count();
      }
      work_(std::move(c));
    }
  }
  Work work_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Connection> queue_;
  size_t idle_ = 0;  // threads waiting for work
  std::atomic<size_t> backlog_{0};
  void count() { backlog_.store(queue_.size() > idle_ ? queue_.size() - idle_ : 0); }  // under mutex_
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

struct ConnectionFront::Impl {
  FrontOptions opt;
  Serve serve;
  int epoll_fd = -1, wake_fd = -1;
  std::atomic<size_t> held{0};
  std::atomic<bool> draining{false};
  Clock::time_point drain_started;  // written before draining is set, read after it is seen

  // Connections arriving at the front: new ones, and kept-alive ones back from a lane.
  std::mutex inbox_mutex;
  std::vector<Connection> inbox;

  // The front thread's own from here on: the connections whose request is arriving,
  struct Waiting {
    Connection c;
    bool got_bytes = false;  // a byte of a request since its start or last reply
    size_t header_end = 0;   // one past the header block in c->buffered (0: not all in yet)
    BodyAnnounced body;
    Clock::time_point last_byte;
  };
  std::map<int, Waiting> waiting;
  size_t front_bytes = 0;  // bytes buffered by the connections in `waiting`
  // and the refused ones, their write side closed, dropping what still comes until their time is up.
  struct Closing {
    Clock::time_point until;
    size_t dropped = 0;  // at most 8 MiB are dropped, then the connection is closed
  };
  std::map<int, Closing> closing;
  // and those whose reply is still going out (ClientConnection::outgoing), with their deadline.
  struct Flushing {
    Connection c;
    Clock::time_point until;
  };
  std::map<int, Flushing> flushing;
  std::vector<char> read_buffer = std::vector<char>(64 << 10);

  std::unique_ptr<Lane> fast, main;
  std::thread front;
  std::mutex drain_mutex;
  bool drained = false;

  Impl(FrontOptions o, Serve s) : opt(std::move(o)), serve(std::move(s)) {
    epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    wake_fd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = wake_fd;
    epoll_ctl(epoll_fd, EPOLL_CTL_ADD, wake_fd, &ev);
    const Lane::Work work = [this](Connection c) { serve_one(std::move(c)); };
    fast = std::make_unique<Lane>(opt.fast_threads, work);
    main = std::make_unique<Lane>(opt.threads, work);
    front = std::thread([this] { front_loop(); });
  }
  ~Impl() {
    close(wake_fd);
    close(epoll_fd);
  }

  void wake() {
    const uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = write(wake_fd, &one, sizeof one);
  }
  void close_connection(int fd) {
    close(fd);
    held.fetch_sub(1);
  }
  void to_front(Connection c) {
    {
      std::lock_guard<std::mutex> lock(inbox_mutex);
      inbox.push_back(std::move(c));
    }
    wake();
  }

  // On a lane's thread.
  void serve_one(Connection c) {
    bool keep = false;
    try {
      keep = serve(*c);
    } catch (...) {
      keep = false;  // the server answers every error itself; a connection whose request threw is ended
      c->after = ClientConnection::After::Close;
    }
    if ((!keep || draining.load()) && c->after == ClientConnection::After::Read)
      c->after = ClientConnection::After::Close;
    if (c->after == ClientConnection::After::Read) {
      c->since = Clock::now();
      c->headers_at = Clock::time_point{};
      c->body_read = false;
      c->body_in_front = 0;
    }
    // The front sends what the socket did not take, lingers or waits for the next request; a lane thread
    // never waits for the client.
    if (c->after == ClientConnection::After::Close && c->outgoing.empty())
      close_connection(c->fd);
    else
      to_front(std::move(c));
  }

  // On the front thread from here on.
  void take(Connection c) {
    const int fd = c->fd;
    if (!c->outgoing.empty()) return start_flush(std::move(c));
    if (c->after == ClientConnection::After::Linger) return start_linger(fd);
    if (c->after == ClientConnection::After::Close) return close_connection(fd);
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;  // level-triggered: each look() reads what it needs or hands it on
    ev.data.fd = fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) {
      close_connection(fd);
      return;
    }
    Waiting& w = waiting[fd];
    w.got_bytes = !c->buffered.empty();
    w.last_byte = Clock::now();
    front_bytes += c->buffered.size();
    w.c = std::move(c);
    look(fd);  // a next request may be read ahead already
  }
  // Out of `waiting` (and of the epoll set), with its bytes off the front's count.
  Connection release(std::map<int, Waiting>::iterator it) {
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, it->first, nullptr);
    Connection c = std::move(it->second.c);
    front_bytes -= c->buffered.size();
    waiting.erase(it);
    return c;
  }
  void dispatch(int fd) {
    auto it = waiting.find(fd);
    const Waiting& w = it->second;
    const bool none = w.header_end != 0 && w.body.none;
    if (w.header_end != 0 && w.c->headers_at == Clock::time_point{}) w.c->headers_at = Clock::now();
    w.c->body_in_front = w.header_end != 0 ? w.c->buffered.size() - w.header_end : 0;
    w.c->body_read = w.header_end != 0 && w.body.has_length && w.c->body_in_front >= w.body.length;
    if (!none && main->backlog() >= opt.max_queued) {  // every thread busy and the queue full: 503
      const std::string line = w.c->buffered.substr(0, w.c->buffered.find_first_of("\r\n"));
      release(it);
      if (opt.on_busy) opt.on_busy(fd, line);
      return start_linger(fd);
    }
    Connection c = release(it);
    (none ? *fast : *main).push(std::move(c));
  }
  void drop(int fd) {
    release(waiting.find(fd));
    close_connection(fd);
  }
  // After a refusal: the write side closed (FIN after the reply), what the client still sends dropped for a
  // moment (0.5 s, at most 8 MiB) so that closing with unread bytes (a reset, which may destroy the reply
  // before it is read) is unlikely, then closed.
  void linger(int fd) {
    release(waiting.find(fd));
    start_linger(fd);
  }
  void start_linger(int fd) {
    shutdown(fd, SHUT_WR);
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.fd = fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) return close_connection(fd);
    closing[fd] = Closing{Clock::now() + std::chrono::milliseconds(500), 0};
  }
  void drop_what_comes(int fd) {
    ssize_t n;
    do {
      n = recv(fd, read_buffer.data(), read_buffer.size(), MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);
    if (n > 0) closing[fd].dropped += static_cast<size_t>(n);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) || closing[fd].dropped > (size_t{8} << 20)) {
      closing.erase(fd);
      shutdown(fd, SHUT_RDWR);
      close_connection(fd);
    }
  }

  // A reply the socket did not take at once: sent as the client reads it, within write_timeout_s; then what
  // the server said follows (the next request, a linger, a close).
  void start_flush(Connection c) {
    const int fd = c->fd;
    epoll_event ev{};
    ev.events = EPOLLOUT | EPOLLRDHUP;
    ev.data.fd = fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) return close_connection(fd);
    const auto until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.write_timeout_s));
    flushing[fd] = Flushing{std::move(c), until};
    flush(fd);
  }
  void flush(int fd) {
    auto it = flushing.find(fd);
    std::string& out = it->second.c->outgoing;
    size_t sent = 0;
    while (sent < out.size()) {
      const ssize_t n = send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent += static_cast<size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      flushing.erase(it);  // the client has gone
      return close_connection(fd);
    }
    out.erase(0, sent);
    if (!out.empty()) return;
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
    Connection c = std::move(it->second.c);
    flushing.erase(it);
    take(std::move(c));
  }

  // Reads what has arrived of the connection's request, as far as the front reads it; hands the connection
  // to a lane once that is in, refuses it (431), or drops it (closed by the client before a request ended).
  void look(int fd) {
    if (closing.count(fd)) return drop_what_comes(fd);
    if (flushing.count(fd)) return flush(fd);
    auto it = waiting.find(fd);
    if (it == waiting.end()) return;
    Waiting& w = it->second;
    ClientConnection& c = *w.c;
    for (;;) {
      bool eof = false;
      const size_t want = w.header_end == 0 ? opt.max_header_bytes + 1 : w.header_end + w.body.length;
      while (c.buffered.size() < want) {
        const size_t chunk = std::min(want - c.buffered.size(), read_buffer.size());
        if (w.header_end != 0 && front_bytes + chunk > opt.front_budget_bytes) return dispatch(fd);  // a lane reads on
        const ssize_t n = recv(fd, read_buffer.data(), chunk, MSG_DONTWAIT);
        if (n > 0) {
          c.buffered.append(read_buffer.data(), static_cast<size_t>(n));
          front_bytes += static_cast<size_t>(n);
          w.got_bytes = true;
          w.last_byte = Clock::now();
          continue;
        }
        if (n == 0) {
          eof = true;
          break;
        }
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        return drop(fd);
      }
      if (w.header_end != 0) {  // the body: in, or cut short by the client (the lane answers that), or not yet
        if (c.buffered.size() >= want || eof) dispatch(fd);
        return;
      }
      const size_t end = header_block_end(c.buffered);
      if (end == std::string::npos) {
        if (c.buffered.size() > opt.max_header_bytes) {
          if (opt.on_headers_too_large) opt.on_headers_too_large(fd);
          return linger(fd);
        }
        if (eof) drop(fd);  // the client has finished sending, and the headers never ended
        return;
      }
      w.header_end = end;
      c.headers_at = w.last_byte = Clock::now();
      w.body = body_announced(c.buffered.substr(0, end));
      if (!w.body.has_length || w.body.length > opt.max_front_body_bytes) return dispatch(fd);
      // The body is the front's to read: on with what has arrived of it.
    }
  }

  // Over the limit: the kept-alive connection idle longest (answered, nothing since), else the one whose
  // request has been arriving longest (a new connection that has sent nothing yet is the newest, not idle).
  void shed() {
    while (held.load() > opt.max_connections && !waiting.empty()) {
      auto victim = waiting.end();
      for (auto it = waiting.begin(); it != waiting.end(); ++it) {
        if (victim == waiting.end()) {
          victim = it;
          continue;
        }
        const bool idle = it->second.c->requests > 0 && !it->second.got_bytes;
        const bool victim_idle = victim->second.c->requests > 0 && !victim->second.got_bytes;
        if (idle != victim_idle ? idle : it->second.c->since < victim->second.c->since) victim = it;
      }
      drop(victim->first);
    }
  }

  void sweep(Clock::time_point now) {
    const auto seconds = [](double s) { return std::chrono::duration<double>(s); };
    const bool stop = draining.load();
    const bool past_grace = stop && now - drain_started > seconds(opt.stop_grace_s);
    std::vector<int> late;
    std::vector<std::pair<int, BodyRefusal>> refused;
    for (const auto& [fd, w] : waiting) {
      if (w.header_end == 0) {
        const auto age = now - w.c->since;
        if (age > seconds(opt.header_timeout_s) || past_grace ||
            (!w.got_bytes && (stop || age > seconds(opt.idle_timeout_s))))
          late.push_back(fd);
        continue;
      }
      BodyRefusal r;
      r.received = w.c->buffered.size() - w.header_end;
      r.declared = w.body.declared;
      r.request_line = w.c->buffered.substr(0, w.c->buffered.find_first_of("\r\n"));
      r.seconds = std::chrono::duration<double>(now - w.c->headers_at).count();
      const double allowed = opt.header_timeout_s + static_cast<double>(r.received) / opt.min_body_bytes_per_s;
      const bool overdue = now - w.c->headers_at > seconds(allowed);
      r.stalled = !overdue && now - w.last_byte >= seconds(opt.read_timeout_s);
      r.stopping = past_grace && !overdue && !r.stalled;
      if (overdue || r.stalled || r.stopping) refused.emplace_back(fd, r);
    }
    for (const int fd : late) drop(fd);
    for (const auto& [fd, r] : refused) {
      if (opt.on_body_refused) opt.on_body_refused(fd, r);
      linger(fd);
    }
    std::vector<int> done;
    for (const auto& [fd, c] : closing)
      if (now >= c.until) done.push_back(fd);
    for (const int fd : done) {
      closing.erase(fd);
      close_connection(fd);
    }
    std::vector<int> unread;  // replies the client did not read in time
    for (const auto& [fd, f] : flushing)
      if (now >= f.until) unread.push_back(fd);
    for (const int fd : unread) {
      flushing.erase(fd);
      close_connection(fd);
    }
  }

  void front_loop() {
    std::vector<epoll_event> events(256);
    Clock::time_point last_sweep = Clock::now();
    for (;;) {
      const int n = epoll_wait(epoll_fd, events.data(), static_cast<int>(events.size()), 50);
      for (int i = 0; i < n; ++i) {
        if (events[i].data.fd == wake_fd) {
          uint64_t count;
          [[maybe_unused]] const ssize_t r = read(wake_fd, &count, sizeof count);
          continue;
        }
        look(events[i].data.fd);
      }
      std::vector<Connection> arrived;
      {
        std::lock_guard<std::mutex> lock(inbox_mutex);
        arrived.swap(inbox);
      }
      for (Connection& c : arrived) take(std::move(c));
      if (held.load() > opt.max_connections) shed();
      const Clock::time_point now = Clock::now();
      if (now - last_sweep >= std::chrono::milliseconds(100) || draining.load()) {
        sweep(now);
        last_sweep = now;
      }
      if (draining.load() && held.load() == 0) return;
    }
  }
};

ConnectionFront::ConnectionFront(FrontOptions options, Serve serve)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(serve))) {}

ConnectionFront::~ConnectionFront() { drain(); }

void ConnectionFront::add(int fd) {
  Impl& m = *impl_;
  if (m.draining.load()) {
    close(fd);
    return;
  }
  m.held.fetch_add(1);
  auto c = std::make_unique<ClientConnection>();
  c->fd = fd;
  c->since = Clock::now();
  m.to_front(std::move(c));
}

void ConnectionFront::drain() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.drain_mutex);
  if (m.drained) return;
  m.drain_started = Clock::now();
  m.draining.store(true);
  m.wake();
  if (m.front.joinable()) m.front.join();  // returns once no connection is held anywhere
  m.fast->stop();
  m.main->stop();
  m.drained = true;
}

size_t ConnectionFront::held() const { return impl_->held.load(); }

}  // namespace nctd::service
