#include "bounds/method.h"

namespace fbv::bounds {

std::string ToString(Method m) {
  switch (m) {
    case Method::kDia: return "dia";
    case Method::kObc: return "obc";
    case Method::kInfc: return "infc";
  }
  return "obc";
}

std::optional<Method> ParseMethod(std::string_view name) {
  if (name == "dia") return Method::kDia;
  if (name == "obc") return Method::kObc;
  if (name == "infc") return Method::kInfc;
  return std::nullopt;
}

}  // namespace fbv::bounds
