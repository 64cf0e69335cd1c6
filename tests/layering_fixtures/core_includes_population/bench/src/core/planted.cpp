// Planted: the one-plant core reaching up into the population layer (a comment with θ1..θ7).
#include "hydroarc/bench/population/sweep.hpp"  // θ1..θ7
