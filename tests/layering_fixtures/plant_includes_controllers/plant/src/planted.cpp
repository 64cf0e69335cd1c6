// Planted: the plant knowing a controller.
#include "hydroarc/controllers/controller.hpp"
