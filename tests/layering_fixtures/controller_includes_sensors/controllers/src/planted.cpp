// Planted: a controller including the plant's simulation, not its nominal model.
#include "hydroarc/plant/sensors.hpp"
