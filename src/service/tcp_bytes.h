#pragma once
// The bytes a TCP socket has received in all (Linux's tcpi_bytes_received, RFC 4898), in a file of its own:
// <linux/tcp.h>, which has the field, and glibc's <netinet/tcp.h>, which httplib includes, both define
// struct tcp_info.
#include <cstdint>

namespace nctd::service {

// 0 when the kernel cannot tell (not a TCP socket, or a kernel before 4.1).
uint64_t tcp_bytes_received(int fd);

}  // namespace nctd::service
