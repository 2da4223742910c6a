#include "verify/paper_tables.h"

#include <cmath>

namespace fbv::verify {

namespace {

// Rows ebar = 1, 0.1, 0.01, 0; columns qbar = 1, 0.1, 0.01, 0 (the seed's layout).
struct Table {
  double v[4][4];
};

// delta = 0.5 (tab:result-example-delta2).
constexpr Table kDia05M{{{7.8382, 6.1745, 6.8838, 5.8479}, {1.4944, 0.5827, 0.5114, 0.8455},
                         {0.6911, 0.4205, 0.4106, 0.4111}, {0.4106, 0.4106, 0.4106, 0.4106}}};
constexpr Table kDia05D{{{2.2515, 1.4414, 2.0497, 1.6949}, {0.5218, 0.1723, 0.1873, 0.2348},
                         {0.2919, 0.1967, 0.2012, 0.2015}, {0.2012, 0.2012, 0.2012, 0.2012}}};
constexpr Table kObc05M{{{1.0067, 1.2809, 1.1684, 0.7606}, {0.2992, 0.2176, 0.2225, 0.2231},
                         {0.3585, 0.1904, 0.2006, 0.2126}, {0.2922, 0.1939, 0.2184, 0.2210}}};
constexpr Table kObc05D{{{0.2299, 0.2959, 0.2989, 0.1881}, {0.1001, 0.0338, 0.0367, 0.0352},
                         {0.1364, 0.0239, 0.0186, 0.0214}, {0.0859, 0.0225, 0.0214, 0.0262}}};
constexpr Table kInf05M{{{5.7924, 4.8118, 4.6637, 4.8519}, {1.8177, 1.5791, 1.3521, 1.1839},
                         {0.7716, 0.7755, 0.7872, 0.7320}, {0.7084, 0.7084, 0.7084, 0.7084}}};
constexpr Table kInf05D{{{1.7492, 1.3098, 1.2638, 1.2542}, {0.5051, 0.4596, 0.3352, 0.3004},
                         {0.1750, 0.1764, 0.1772, 0.1747}, {0.1731, 0.1731, 0.1731, 0.1731}}};
// delta = 0.25 (tab:result-example-delta3).
constexpr Table kDia025M{{{0.5423, 0.5206, 0.4392, 0.4477}, {0.3019, 0.2980, 0.3295, 0.3259},
                          {0.3825, 0.3841, 0.3833, 0.3749}, {0.3847, 0.3847, 0.3847, 0.3847}}};
constexpr Table kDia025D{{{0.1401, 0.1481, 0.1219, 0.1247}, {0.0539, 0.0507, 0.0490, 0.0556},
                          {0.0446, 0.0447, 0.0446, 0.0469}, {0.0436, 0.0436, 0.0436, 0.0436}}};
constexpr Table kObc025M{{{0.5290, 0.5180, 0.4114, 0.4187}, {0.2383, 0.1887, 0.1872, 0.1872},
                          {0.2845, 0.1934, 0.1861, 0.1973}, {0.2442, 0.1684, 0.1917, 0.1963}}};
constexpr Table kObc025D{{{0.1333, 0.1567, 0.1144, 0.1033}, {0.0480, 0.0256, 0.0238, 0.02171},
                          {0.0607, 0.0071, 0.0028, 0.0010}, {0.0620, 0.0071, 0.0033, 1.8e-6}}};
constexpr Table kInf025M{{{1.4121, 1.2769, 0.7809, 0.8154}, {0.2790, 0.2657, 0.2613, 0.2747},
                          {0.2996, 0.2536, 0.2695, 0.2359}, {0.2581, 0.2581, 0.2581, 0.2581}}};
constexpr Table kInf025D{{{0.3441, 0.3250, 0.1602, 0.1678}, {0.0891, 0.0787, 0.0825, 0.0851},
                          {0.0613, 0.0911, 0.0667, 0.0626}, {0.0812, 0.0812, 0.0812, 0.0812}}};

int NoiseIndex(double v) {
  const double levels[4] = {1.0, 0.1, 0.01, 0.0};
  for (int i = 0; i < 4; ++i)
    if (std::abs(v - levels[i]) <= 1e-12) return i;
  return -1;
}

}  // namespace

std::optional<PaperMD> PaperTableValue(Method method, double delta, double ebar, double qbar) {
  const int row = NoiseIndex(ebar), col = NoiseIndex(qbar);
  if (row < 0 || col < 0) return std::nullopt;
  const bool half = std::abs(delta - 0.5) <= 1e-12;
  if (!half && std::abs(delta - 0.25) > 1e-12) return std::nullopt;
  const Table* m = nullptr;
  const Table* d = nullptr;
  switch (method) {
    case Method::kDia: m = half ? &kDia05M : &kDia025M, d = half ? &kDia05D : &kDia025D; break;
    case Method::kObc: m = half ? &kObc05M : &kObc025M, d = half ? &kObc05D : &kObc025D; break;
    case Method::kInfc: m = half ? &kInf05M : &kInf025M, d = half ? &kInf05D : &kInf025D; break;
  }
  return PaperMD{m->v[row][col], d->v[row][col]};
}

std::optional<double> PaperSecondsPerRun(Method method, double delta) {
  const bool half = std::abs(delta - 0.5) <= 1e-12;
  if (!half && std::abs(delta - 0.25) > 1e-12) return std::nullopt;
  switch (method) {
    case Method::kDia: return half ? 83.1 : 95.7;
    case Method::kObc: return half ? 28.4 : 39.9;
    case Method::kInfc: return half ? 80.8 : 105.1;
  }
  return std::nullopt;
}

}  // namespace fbv::verify
