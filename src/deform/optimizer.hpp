#pragma once
// Which NLP solver deforms a path: Ipopt (the default, as in the thesis) or NLopt.

namespace bb::deform {

enum class Optimizer { kIpopt, kNloptLbfgs, kNloptSlsqp };
[[nodiscard]] const char* to_string(Optimizer optimizer);

}  // namespace bb::deform
