// Must not compile: the control layer cannot see the MAC's headers (src/CMakeLists.txt,
// tests/layers/CMakeLists.txt).
#include "ncsmac/control/control_loop.hpp"
#include "ncsmac/mac/frame.hpp"

int main() { return 0; }
