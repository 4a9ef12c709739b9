// Numbers written into the files we hand out (plant.yaml, AutomationML, Nav2
// YAML, station lists): the shortest decimal text that reads back to the very
// same double, in the C locale, never in exponent form for ordinary lengths
// (std::to_chars' shortest round-trip form).
#pragma once

#include <string>

namespace plantshadow {

std::string ShortestDecimal(double v);

}  // namespace plantshadow
