// the renderer knows no engine: refused
#include "hapto/engine/haptics/haptic_world.hpp"
