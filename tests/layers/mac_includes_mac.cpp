// Must compile: the control case of the layer tests, a program that links ncsmac_mac and
// includes its own layer and the layers below it (tests/layers/CMakeLists.txt).
#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"

int main() { return ncsmac::mac::registered_protocols().empty() ? 1 : 0; }
