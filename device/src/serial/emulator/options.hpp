// options.hpp: the emulator's command line.
#pragma once

#include <stdexcept>
#include <string>

#include "firmware.hpp"

namespace hapto::emulator {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  bool help = false;
  std::string model;         // empty: the embedded default model
  double duration_s = 0.0;   // hosts may come and go; 0: until a signal or the host closes
  long close_after_ms = -1;  // close the pty and exit at this device time
  FirmwareDef firmware;      // watchdog and fault injection
  int sched_fifo = 0;        // > 0: run the 1 kHz loop SCHED_FIFO at this priority (as the
                             // firmware's timer interrupt is), where the system allows
};

// throws UsageError naming the flag
Options parse_options(int argc, const char* const* argv);
const char* usage();

}  // namespace hapto::emulator
