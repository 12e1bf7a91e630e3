#include "ncsmac/mac/time_contract.hpp"

#include <stdexcept>
#include <string>

namespace ncsmac::mac {

void CallTimeCheck::throw_time_went_back(const char* machine, std::uint32_t loop,
                                         const char* call, TimeNs previous, TimeNs now) {
  std::string who = machine;
  if (loop != 0) who += " of loop " + std::to_string(loop);
  throw std::logic_error(who + ": " + call + " at " + std::to_string(now) +
                         " ns, before the previous call at " + std::to_string(previous) +
                         " ns; a runtime must never pass a decreasing now");
}

}  // namespace ncsmac::mac
