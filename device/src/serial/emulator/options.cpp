// options.cpp: flags of hapto-emulator, each value checked with the flag named.
#include "options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace hapto::emulator {

namespace {

double number(const std::string& flag, const char* text, double lo, double hi) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw UsageError(flag + ": '" + text + "' is not a number");
  }
  if (v < lo || v > hi) {
    throw UsageError(flag + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return v;
}

long integer(const std::string& flag, const char* text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0) {
    throw UsageError(flag + ": '" + text + "' is not a whole number");
  }
  if (v < lo || v > hi) {
    throw UsageError(flag + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return v;
}

}  // namespace

const char* usage() {
  return "usage: hapto-emulator [--model FILE] [--duration S] [fault injection]\n"
         "\n"
         "Emulates the 7-DOF interface's firmware on a pseudo-terminal: prints\n"
         "'pty /dev/pts/N' on the first line, waits for a host to open it, then runs the\n"
         "simulated device at 1 kHz behind the serial protocol (docs/protocol.md).\n"
         "\n"
         "  --model FILE          device model (default: the embedded delta7 model)\n"
         "  --duration S          run S seconds, serving hosts one after another;\n"
         "                        0 (default): until SIGINT/SIGTERM or the host closes\n"
         "  --watchdog-ms T       zero torque after T ms without a valid command (10)\n"
         "  --corrupt-every N     flip one bit in every Nth state frame\n"
         "  --drop-every N        do not send every Nth state frame\n"
         "  --stall-after-ms T    at device time T ms ...\n"
         "  --stall-ms D          ... send no state frames for D ms\n"
         "  --close-after-ms T    close the pty and exit at device time T ms\n"
         "  --hand K              an operator's hand holds the handle where it starts,\n"
         "                        K N/m stiff (default: nobody holds it)\n"
         "  --seed N              which bits --corrupt-every flips (1)\n"
         "  --sched-fifo P        run the 1 kHz loop SCHED_FIFO at priority P (1-99), as the\n"
         "                        firmware's timer interrupt is; a note when not allowed\n"
         "  --help                this text\n"
         "\n"
         "Device time starts when the host opens the pty. Exit status: 0 ok, 1 the pty\n"
         "could not be made, 2 bad command line, 3 bad model file.\n";
}

Options parse_options(int argc, const char* const* argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      o.help = true;
      continue;
    }
    // every other flag takes one value
    if (i + 1 >= argc) throw UsageError(flag + ": needs a value (see --help)");
    const char* v = argv[++i];
    constexpr long kDay = 86400000;
    if (flag == "--model") {
      o.model = v;
    } else if (flag == "--duration") {
      o.duration_s = number(flag, v, 0.0, 86400.0);
    } else if (flag == "--watchdog-ms") {
      o.firmware.watchdog_ms = static_cast<int>(integer(flag, v, 1, 10000));
    } else if (flag == "--corrupt-every") {
      o.firmware.corrupt_every = static_cast<int>(integer(flag, v, 0, 1000000));
    } else if (flag == "--drop-every") {
      o.firmware.drop_every = static_cast<int>(integer(flag, v, 0, 1000000));
    } else if (flag == "--stall-after-ms") {
      o.firmware.stall_after_ms = integer(flag, v, 0, kDay);
    } else if (flag == "--stall-ms") {
      o.firmware.stall_ms = integer(flag, v, 0, kDay);
    } else if (flag == "--close-after-ms") {
      o.close_after_ms = integer(flag, v, 0, kDay);
    } else if (flag == "--hand") {
      o.firmware.hand_n_per_m = number(flag, v, 1.0, 1e5);
    } else if (flag == "--sched-fifo") {
      o.sched_fifo = static_cast<int>(integer(flag, v, 1, 99));
    } else if (flag == "--seed") {
      o.firmware.seed = static_cast<std::uint64_t>(integer(flag, v, 0, 0x7FFFFFFF));
    } else {
      throw UsageError("unknown flag '" + flag + "' (see --help)");
    }
  }
  if (o.firmware.stall_ms > 0 && o.firmware.stall_after_ms < 0) {
    throw UsageError("--stall-ms: needs --stall-after-ms");
  }
  return o;
}

}  // namespace hapto::emulator
