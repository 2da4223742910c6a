#include <iostream>
#include "bounds/interval.h"
int main() {
  const std::string st = fbv::bounds::RoundingSelfTest();
  std::cout << (st.empty() ? "rounding ok" : st) << "\n";
  return st.empty() ? 0 : 70;
}
