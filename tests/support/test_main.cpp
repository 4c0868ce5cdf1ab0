// main() of the test binaries with flags of their own (test_flags.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "support/test_flags.h"

namespace sekiryu::test {
Flags& flags() {
  static Flags f;
  return f;
}
}  // namespace sekiryu::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);  // takes the --gtest_* flags out of argv
  auto& f = sekiryu::test::flags();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--cpu-reference=", 0) == 0) {
      f.cpu_reference = a.substr(16);
    } else if (a == "--regenerate-demo") {
      f.regenerate_demo = true;
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s' (flags: --cpu-reference=DIR, --regenerate-demo, --gtest_*)\n",
                   argv[0], a.c_str());
      return 2;
    }
  }
  return RUN_ALL_TESTS();
}
