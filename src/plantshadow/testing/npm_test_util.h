// npm packages for tests, installed once for all test processes.
//
// ctest runs every test case as its own process, two at a time, so two cases
// that need the same packages can start their install into one folder at once;
// in a fresh clone that left a node_modules tree with files missing (xml2js's
// "Cannot find module './defaults'") that later installs took as complete.
// OnceUnderLock(dir, install) is a shell command that runs `install` under an
// exclusive flock(1) on dir/.npm-install.lock, only when the marker
// dir/node_modules/.plantshadow-installed is missing, after removing whatever
// dir/node_modules holds, and writes the marker only when `install` succeeded:
// an interrupted or failed install is redone by the next test.
#pragma once

#include <string>

namespace plantshadow::npm_test {

inline std::string OnceUnderLock(const std::string& dir, const std::string& install) {
  const std::string modules = "'" + dir + "/node_modules'";
  const std::string marker = "'" + dir + "/node_modules/.plantshadow-installed'";
  return "mkdir -p '" + dir + "' && ( flock 9 && { [ -f " + marker + " ] || { rm -rf " + modules + " && " + install +
         " && touch " + marker + "; }; } ) 9>'" + dir + "/.npm-install.lock'";
}

}  // namespace plantshadow::npm_test
