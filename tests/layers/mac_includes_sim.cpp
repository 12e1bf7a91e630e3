// Must not compile: the mac layer (ncsmac_mac, what the testbed and the GNU Radio blocks
// link) cannot see the simulator's headers (src/CMakeLists.txt, tests/layers/CMakeLists.txt).
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/sim/simulator.hpp"

int main() { return 0; }
