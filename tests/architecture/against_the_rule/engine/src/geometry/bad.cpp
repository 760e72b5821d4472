// a geometry file that uses the runtime above it: refused
#include "hapto/engine/runtime/engine.hpp"
