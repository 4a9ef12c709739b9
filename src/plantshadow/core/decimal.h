// Numbers written into the files we hand out (plant.yaml, AutomationML, Nav2
// YAML, station lists): the shortest text that reads back to the very same
// double, independent of the locale (std::to_chars' shortest round-trip form:
// plain or exponent notation, whichever is shorter: "2.5", "-12", "1e-05").
#pragma once

#include <string>

namespace plantshadow {

std::string ShortestDecimal(double v);

}  // namespace plantshadow
