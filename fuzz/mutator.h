// A deterministic mutation fuzzer for the parsers (issue 17): from a seed
// corpus, each mutant is 1..4 stacked edits (bit flips, interesting bytes,
// deleted, repeated or truncated spans, inserted tokens that broke parsers
// before: 1e999, 1e30, huge integers, long runs, quotes and brackets).
// The same seed gives the same mutants, so a failure is reproducible by its
// kind and index; `make fuzz` runs many more of them than `make test`.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace plantshadow::fuzz {

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}

  std::string Mutate(const std::string& seed_text) {
    std::string s = seed_text;
    const int edits = 1 + static_cast<int>(Below(4));
    for (int e = 0; e < edits; ++e) Edit(s);
    return s;
  }

 private:
  size_t Below(size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  void Edit(std::string& s) {
    using namespace std::string_literals;
    static const std::vector<std::string> kTokens = {
        "1e999", "-1e999", "1e30", "-1e30", "nan", ".nan", "inf", "null", "true", "[]", "{}", "\"\"", "''",
        "18446744073709551616", "-9223372036854775809", "4294967296", "0x1F", "-0", "1e-400", "\\u0000",
        "\\ud800", "\xff\xfe", "<!--", "]]>", "<![CDATA[", "&amp;", "&#0;", "%s%n", "\r\n\r\n", "\r\n", ":", "---",
        "*a", "&a", "!!binary", "? ", "- ", "\t", ",,,,", "\"", "{", "}", "[", "]", "<", ">", "/", "\\",
        std::string(1000, 'A'), std::string(300, '['), std::string(300, '{'), std::string(64, '9')};
    // The ""s literal keeps the leading NUL and has exactly its 24 bytes (a
    // length given by hand once read past the literal's end: ASan found it).
    static const std::string kBytes = "\0\xff\"{}[]:,\n-9.e'\\<>&=#%\r "s;
    const size_t n = s.size();
    switch (Below(7)) {
      case 0:  // flip a bit
        if (n) s[Below(n)] = static_cast<char>(s[Below(n)] ^ (1 << Below(8)));
        break;
      case 1:  // an interesting byte
        if (n) s[Below(n)] = kBytes[Below(kBytes.size())];
        break;
      case 2: {  // delete a span
        if (!n) break;
        const size_t at = Below(n);
        s.erase(at, 1 + Below(std::min<size_t>(32, n - at)));
        break;
      }
      case 3: {  // repeat a span
        if (!n) break;
        const size_t at = Below(n), len = 1 + Below(std::min<size_t>(64, n - at));
        const std::string span = s.substr(at, len);
        const int times = 1 + static_cast<int>(Below(8));
        for (int t = 0; t < times && s.size() < (1u << 20); ++t) s.insert(at, span);
        break;
      }
      case 4:  // insert a token
        s.insert(Below(n + 1), kTokens[Below(kTokens.size())]);
        break;
      case 5:  // truncate
        s.resize(Below(n + 1));
        break;
      default: {  // replace a number by a token
        for (int tries = 0; tries < 8 && n; ++tries) {
          const size_t at = Below(n);
          if (s[at] < '0' || s[at] > '9') continue;
          size_t end = at;
          while (end < s.size() && ((s[end] >= '0' && s[end] <= '9') || s[end] == '.')) ++end;
          s.replace(at, end - at, kTokens[Below(6)]);
          break;
        }
      }
    }
  }

  std::mt19937 rng_;
};

// Mutants per input kind: PLANTSHADOW_FUZZ_MUTANTS, else `fallback`.
inline int MutantsPerKind(int fallback) {
  const char* env = std::getenv("PLANTSHADOW_FUZZ_MUTANTS");
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? n : fallback;
}

}  // namespace plantshadow::fuzz
