// libFuzzer target: the HTTP request path of `nctd serve`, from the bytes a
// client sends to the bytes it gets back, without a socket
// (service::Server::handle_bytes): httplib's request-line and header parser,
// the server's hooks (methods, Content-Length, multipart, encodings), the body
// reader with its decoded-size limit (64 KiB here, so that a gzip or chunked
// body over it fits in an input), the endpoints of service/handlers.h (every
// solve capped at 0.01 s) and the access log. Up to 8 requests per input, as on
// a kept-alive connection.
//
// Beyond "no crash, no sanitizer report": no reply is a 500 (a fault of nctd:
// every other exception than nctd's own errors, and InternalError, become 500);
// every reply is an HTTP status line whose JSON body (when it says it is JSON
// and has one) is strict JSON in UTF-8, and an error body's "status" is the
// reply's; every access-log line is JSON as well.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "service/connection_front.h"
#include "service/server.h"

namespace {

[[noreturn]] void finding(const char* what, const std::string& reply) {
  std::fprintf(stderr, "fuzz_request: %s\n%s\n", what, reply.substr(0, 2000).c_str());
  std::abort();
}

void check_json(const std::string& text, const char* what, const std::string& reply) {
  if (!nlohmann::json::accept(text)) finding(what, reply);  // strict, and UTF-8 checked
}

// One reply as written: interim 100 Continue lines first, then the status line, headers and body.
void check_reply(std::string reply) {
  while (reply.rfind("HTTP/1.1 100", 0) == 0) {
    const size_t end = reply.find("\r\n\r\n");
    if (end == std::string::npos) finding("a 100 Continue without its end", reply);
    reply.erase(0, end + 4);
  }
  if (reply.size() < 12 || reply.compare(0, 9, "HTTP/1.1 ") != 0) finding("not an HTTP/1.1 status line", reply);
  const int status = std::atoi(reply.substr(9, 3).c_str());
  if (status < 200 || status > 599) finding("a status outside 200-599", reply);
  if (status == 500) finding("a 500 reply (a fault of nctd)", reply);
  const size_t end = reply.find("\r\n\r\n");
  if (end == std::string::npos) finding("a reply without the end of its headers", reply);
  const std::string head = reply.substr(0, end);
  const std::string body = reply.substr(end + 4);
  if (body.empty()) return;                                                      // HEAD, or no content
  if (head.find("Content-Type: application/json") == std::string::npos) return;  // the HTML report
  // httplib's own transformations of a JSON body: compressed for a client that accepts gzip or br, or cut to
  // the ranges a Range header asked for.
  if (head.find("\r\nContent-Encoding:") != std::string::npos || status == 206) return;
  check_json(body, "a JSON reply that is not JSON (or not UTF-8)", reply);
  const nlohmann::json j = nlohmann::json::parse(body);
  if (status >= 400) {
    if (!j.is_object() || !j.contains("error") || !j["error"].is_object()) finding("an error without error", reply);
    const nlohmann::json& e = j["error"];
    if (!e.contains("status") || e["status"] != status) finding("an error body whose status is not the reply's", reply);
    if (!e.contains("message") || !e["message"].is_string()) finding("an error without a message", reply);
  }
}

nctd::service::Server& server() {
  static nctd::service::Server* s = [] {
    nctd::service::ServeOptions opt;
    opt.max_body_bytes = 64 << 10;
    opt.limits.max_time_limit_s = 0.01;
    opt.job_time_limit_s = 0.01;  // POST /jobs too: a job's solve runs on the worker, capped like the rest
    opt.workers = 1;
    opt.queue = 0;
    opt.log = [](const std::string& line) { check_json(line, "an access-log line that is not JSON", line); };
    return new nctd::service::Server(opt);  // never destroyed: the process ends with the fuzzer
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // The connection front's readings of a request's start (it runs them on every socket's bytes).
  const size_t end = nctd::service::header_block_end(bytes);
  if (end != std::string::npos) {
    if (end > bytes.size()) finding("a header block that ends past the bytes", bytes);
    const nctd::service::BodyAnnounced body = nctd::service::body_announced(bytes.substr(0, end));
    if (body.none && body.has_length && body.length > 0) finding("no body and a body announced", bytes);
  }
  const std::vector<std::string> replies = server().handle_bytes(bytes);  // an escaping exception is a finding
  for (const std::string& reply : replies) check_reply(reply);
  return 0;
}
