// a device file that knows a scene: refused
#include "hapto/engine/scene/scene_model.hpp"
