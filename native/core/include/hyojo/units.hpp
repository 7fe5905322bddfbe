// Length units of the core: option lengths are millimetres, the registration works in centimetres.
#pragma once

namespace hyojo {

constexpr double kMillimetresPerCentimetre = 10.0;

}  // namespace hyojo
