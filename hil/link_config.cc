#include "hil/link_config.h"

#include <arpa/inet.h>

#include <algorithm>
#include <array>

namespace quadsim {

const char* toString(LinkProtocol p) {
  switch (p) {
    case LinkProtocol::kRaw: return "raw";
    case LinkProtocol::kFramed: return "framed";
    case LinkProtocol::kAscii: return "ascii";
  }
  return "?";
}

const char* toString(LinkTransport t) { return t == LinkTransport::kUdp ? "udp" : "serial"; }

LinkFailsafe parseFailsafe(const ConfigNode& node) {
  const std::string f = node.asString();
  if (f == "hold") return LinkFailsafe::kHold;
  if (f == "cut") return LinkFailsafe::kCut;
  node.fail("expected hold or cut, got \"" + f + "\"");
}

std::vector<int> parseChannelMap(const ConfigNode& n, size_t n_rotors, int max_channel, const std::string& output) {
  const std::string outputs = output + "s";
  if (!n.isSequence()) n.fail("expected a list of " + outputs + ", one per rotor");
  if (n.size() != n_rotors)
    n.fail("expected " + std::to_string(n_rotors) + " " + outputs + " (one per rotor of the vehicle), got " +
           std::to_string(n.size()));
  std::vector<int> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const int ch = static_cast<int>(n[i].inRange(1, max_channel));
    if (static_cast<double>(ch) != n[i].asDouble())
      n[i].fail("expected a whole channel number 1.." + std::to_string(max_channel));
    if (std::find(out.begin(), out.end(), ch) != out.end())
      n[i].fail(output + " " + std::to_string(ch) + " drives two rotors");
    out.push_back(ch);
  }
  return out;
}

HostPort parseHostPort(const std::string& text, const ConfigNode& where) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    where.fail("expected host:port, got \"" + text + "\"");
  HostPort hp;
  hp.host = text.substr(0, colon);
  if (hp.host == "localhost") hp.host = "127.0.0.1";
  in_addr addr{};
  if (inet_pton(AF_INET, hp.host.c_str(), &addr) != 1)
    where.fail("expected an IPv4 address (or localhost) before the port, got \"" + hp.host + "\"");
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port) > 65535)
    where.fail("expected a port 0..65535, got \"" + port + "\"");
  hp.port = static_cast<uint16_t>(std::stoul(port));
  return hp;
}

LinkConfig parseLinkConfig(const ConfigNode& n) {
  LinkConfig c;
  if (n.isNull()) return c;
  n.expectMap({"transport", "protocol", "peer", "bind", "rate_hz", "lockstep", "timeout_s",
               "failsafe", "startup_timeout_s", "device", "baud"});
  if (n.has("transport")) {
    const std::string t = n.get("transport").asString();
    if (t == "udp") c.transport = LinkTransport::kUdp;
    else if (t == "serial") c.transport = LinkTransport::kSerial;
    else n.get("transport").fail("expected udp or serial, got \"" + t + "\"");
  }
  c.protocol = c.transport == LinkTransport::kUdp ? LinkProtocol::kRaw : LinkProtocol::kFramed;
  if (n.has("protocol")) {
    const ConfigNode p = n.get("protocol");
    const std::string s = p.asString();
    if (s == "raw") c.protocol = LinkProtocol::kRaw;
    else if (s == "framed") c.protocol = LinkProtocol::kFramed;
    else if (s == "ascii") c.protocol = LinkProtocol::kAscii;
    else p.fail("expected raw, framed or ascii, got \"" + s + "\"");
    if (c.transport == LinkTransport::kUdp && c.protocol == LinkProtocol::kAscii)
      p.fail("ascii is the serial form: use transport: serial, or raw or framed over udp");
    if (c.transport == LinkTransport::kSerial && c.protocol == LinkProtocol::kRaw)
      p.fail("raw has no message boundaries on a byte stream: use framed or ascii over serial");
  }
  if (n.has("peer")) c.peer = parseHostPort(n.get("peer").asString(), n.get("peer"));
  if (n.has("bind")) c.bind = parseHostPort(n.get("bind").asString(), n.get("bind"));
  if (c.transport == LinkTransport::kUdp && c.peer.port == 0)
    (n.has("peer") ? n.get("peer") : n).fail("the peer needs a port (1..65535)");
  if (n.has("rate_hz")) c.rate_hz = n.get("rate_hz").inRange(1, 100000);
  c.lockstep = n.getBool("lockstep", c.lockstep);
  if (n.has("timeout_s")) c.timeout_s = n.get("timeout_s").inRange(1e-4, 60);
  if (n.has("startup_timeout_s")) c.startup_timeout_s = n.get("startup_timeout_s").inRange(1e-3, 3600);
  if (n.has("failsafe")) c.failsafe = parseFailsafe(n.get("failsafe"));
  if (n.has("device")) c.device = n.get("device").asString();
  if (n.has("baud")) {
    static const std::array<int, 12> kBauds = {9600,   19200,  38400,  57600,   115200,  230400,
                                               460800, 500000, 576000, 921600, 1000000, 2000000};
    const long long b = n.get("baud").asInt();
    if (std::find(kBauds.begin(), kBauds.end(), b) == kBauds.end())
      n.get("baud").fail("unsupported baud rate " + std::to_string(b) +
                         " (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, "
                         "921600, 1000000, 2000000)");
    c.baud = static_cast<int>(b);
  }
  if (c.transport == LinkTransport::kSerial && c.device.empty())
    n.fail("a serial link needs device: (e.g. /dev/ttyUSB0 or a pty)");
  return c;
}

}  // namespace quadsim
