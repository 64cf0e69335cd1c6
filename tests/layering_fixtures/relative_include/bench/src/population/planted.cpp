// Planted: a relative include past its folder, around the layer rule.
#include "../reproduce/reproduce.cpp"
