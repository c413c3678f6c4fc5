// quadsim-fc: a reference external flight controller for quadsim's HIL link, and the
// example to copy for your own firmware. It waits for state messages, flies quadsim's
// cascaded controller on them (fc/flight_computer.h) and answers each with motor commands:
//
//   quadsim-fc --scenario S.yaml [--bind 127.0.0.1:9002] [--protocol raw|framed]
//   quadsim-fc --scenario S.yaml --serial /dev/ttyUSB0 [--baud 921600] [--protocol framed|ascii]
//   quadsim-fc --scenario S.yaml --pty [--protocol framed|ascii]   # prints the pty to open
//
// It reads the same scenario file as the simulator: the vehicle (for the mixer and the
// gains), the link's protocol and rate, the estimator settings and (raw, ascii) the timeline.
// It exits 0 after quadsim's end-of-run message (framed) or after --idle-exit-s of silence.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "engine/core/errors.h"
#include "fc/flight_computer.h"
#include "fc/rejection_report.h"
#include "hil/transport.h"

namespace po = boost::program_options;
using namespace quadsim;

namespace {

// Writes `text` to `path` atomically (a test polls for the file).
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text << "\n";
  }
  std::rename(tmp.c_str(), path.c_str());
}

// The rejections on stderr, as they happen (rate-limited, fc/rejection_report.h).
void reportRejections(RejectionReport& report, const FlightComputer& fc, bool at_end) {
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (const auto line = report.update(fc.rejected(), fc.lastRejection(), now_s, at_end))
    std::fprintf(stderr, "%s\n", line->c_str());
}

int run(const po::variables_map& vm) {
  std::vector<std::string> sets;
  if (vm.count("set")) sets = vm["set"].as<std::vector<std::string>>();
  const ScenarioConfig sc = loadScenario(vm["scenario"].as<std::string>(), sets);
  LinkConfig link = sc.link;
  const bool serial = vm.count("serial") || vm.count("pty");
  if (vm.count("protocol")) {
    const std::string p = vm["protocol"].as<std::string>();
    link.protocol = p == "raw" ? LinkProtocol::kRaw : p == "ascii" ? LinkProtocol::kAscii : LinkProtocol::kFramed;
    if (p != "raw" && p != "framed" && p != "ascii")
      throw InputError("--protocol", 0, "", "expected raw, framed or ascii, got \"" + p + "\"");
  } else if (serial && link.protocol == LinkProtocol::kRaw) {
    link.protocol = LinkProtocol::kFramed;
  }
  const StreamFraming framing = link.protocol == LinkProtocol::kAscii ? StreamFraming::kAscii : StreamFraming::kFramed;
  const std::string port_file = vm.count("port-file") ? vm["port-file"].as<std::string>() : "";
  const bool quiet = vm.count("quiet") > 0;

  // The link: a UDP socket that answers whoever sent the state, or a serial line.
  std::unique_ptr<Transport> transport;
  UdpSocket* udp = nullptr;
  if (vm.count("pty")) {
    std::string slave;
    const int master = openPtyMaster(&slave);
    transport = std::make_unique<SerialPort>(master, "pty " + slave, link.baud, framing);
    if (!quiet) std::printf("quadsim-fc: %s on pty %s\n", toString(link.protocol), slave.c_str());
    if (!port_file.empty()) writeAtomically(port_file, slave);
  } else if (vm.count("serial")) {
    const std::string device = vm["serial"].as<std::string>();
    const int baud = vm.count("baud") ? vm["baud"].as<int>() : link.baud;
    transport = std::make_unique<SerialPort>(device, baud, framing);
    if (!quiet) std::printf("quadsim-fc: %s on %s at %d baud\n", toString(link.protocol), device.c_str(), baud);
  } else {
    HostPort bind = link.peer;  // where the simulator sends
    if (vm.count("bind")) {
      const ConfigNode where = ConfigNode::parse("x", "--bind");
      bind = parseHostPort(vm["bind"].as<std::string>(), where);
    }
    auto socket = std::make_unique<UdpSocket>(bind);
    udp = socket.get();
    if (!quiet) std::printf("quadsim-fc: %s on udp %s\n", toString(link.protocol), socket->local().str().c_str());
    if (!port_file.empty()) writeAtomically(port_file, std::to_string(socket->local().port));
    transport = std::move(socket);
  }
  std::fflush(stdout);

  // The loop: one state in, one command out.
  FlightComputer fc(sc, link.protocol);
  const double idle_exit_s = vm["idle-exit-s"].as<double>();
  const double startup_wait_s = vm["startup-wait-s"].as<double>();
  std::vector<uint8_t> message;
  RejectionReport rejections;
  bool started = false;
  auto last = std::chrono::steady_clock::now();
  while (!fc.done()) {
    const Received r = transport->receive(&message, 0.1);
    const double quiet_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count();
    if (r != Received::kMessage) {
      reportRejections(rejections, fc, false);  // those held back by the rate limit, once it allows
      if (started && quiet_s > idle_exit_s) break;
      if (!started && quiet_s > startup_wait_s) {
        std::fprintf(stderr, "quadsim-fc: no state message within %g s\n", startup_wait_s);
        return 3;
      }
      continue;
    }
    started = true;
    last = std::chrono::steady_clock::now();
    const std::vector<uint8_t> answer = fc.answer(message);
    reportRejections(rejections, fc, false);
    if (answer.empty()) continue;
    if (udp) udp->answerLastSender();
    transport->send(answer.data(), answer.size());
  }
  reportRejections(rejections, fc, true);
  if (!quiet)
    std::printf("quadsim-fc: %llu states answered, %llu rejected\n",
                static_cast<unsigned long long>(fc.answered()), static_cast<unsigned long long>(fc.rejected()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "quadsim-fc: reference external flight controller for quadsim's HIL link\n\n"
      "Usage: quadsim-fc --scenario FILE [options]\n\noptions");
  opts.add_options()
      ("help,h", "this help")
      ("scenario", po::value<std::string>(), "the scenario quadsim flies (vehicle, link, timeline)")
      ("set", po::value<std::vector<std::string>>(), "key=value override of the scenario, as quadsim run --set")
      ("protocol", po::value<std::string>(), "raw | framed | ascii (default: the scenario's link)")
      ("bind", po::value<std::string>(), "udp host:port to listen on (default: the link's peer); port 0 = any")
      ("port-file", po::value<std::string>(), "write the bound udp port (or the pty path) to this file")
      ("serial", po::value<std::string>(), "serial device instead of udp")
      ("baud", po::value<int>(), "serial baud rate (default: the link's)")
      ("pty", "open a pseudo-terminal and print its path; quadsim opens that as its device")
      ("idle-exit-s", po::value<double>()->default_value(2.0), "exit after this much silence once started")
      ("startup-wait-s", po::value<double>()->default_value(60.0), "give up when no state comes this long")
      ("quiet,q", "print nothing but errors");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (!vm.count("scenario")) {
      std::cerr << "quadsim-fc: missing --scenario (see --help)\n";
      return 2;
    }
    return run(vm);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const po::error& e) {
    std::cerr << "quadsim-fc: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "quadsim-fc: " << e.what() << "\n";
    return 3;
  }
}
