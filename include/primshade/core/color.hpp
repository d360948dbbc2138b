// The sRGB transfer functions (IEC 61966-2-1), applied above 1 by the same formula.
#pragma once

namespace primshade {

float srgbToLinear(float encoded);
float linearToSrgb(float linear);
double srgbToLinear(double encoded);
double linearToSrgb(double linear);

}  // namespace primshade
