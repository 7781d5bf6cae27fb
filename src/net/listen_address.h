#pragma once
// Keeps c10d's TCPStore server on the rendezvous address. LibTorch 1.13's TCPStore listens on
// the wildcard address (getaddrinfo(nullptr, port, AI_PASSIVE)) with no option to choose;
// while a ListenAddressScope is alive, such passive lookups resolve the given host instead,
// so the server binds that address only. Other lookups are untouched.
#include <string>

namespace pcl_smac::net::detail {

class ListenAddressScope {
 public:
  explicit ListenAddressScope(const std::string& host);
  ~ListenAddressScope();
  ListenAddressScope(const ListenAddressScope&) = delete;
  ListenAddressScope& operator=(const ListenAddressScope&) = delete;
};

/// The numeric address of this machine's interface that reaches host:port (a UDP
/// connect, which sends nothing); throws pcl_smac::Error when there is none.
std::string localAddressTowards(const std::string& host, int port);

}  // namespace pcl_smac::net::detail
