// A subcommand that ends with a status other than success but without an error to print as
// "error: …" (an interrupted or partly failed sweep) throws this; main() prints `message`
// and returns `code`.
#pragma once

#include <string>

namespace ncsmac::cli {

struct CommandExit {
  int code = 0;
  std::string message;
};

}  // namespace ncsmac::cli
