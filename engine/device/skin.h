// Fingertip-skin normal force–indentation law F = g(δ) and its inverse δ = g⁻¹(F). Both are strictly
// increasing and continuous with g(0) = 0, so the inverse is unique (Pawluk & Howe 1999: stiffness rises
// with indentation; Serina et al. 1997: F = (b/m)(e^{mδ} − 1)).
#pragma once

#include "engine/device/params.h"

namespace hapticd::device {

// Normal force (N) at indentation delta_m (m); 0 for delta_m ≤ 0.
double skin_force_N(const SkinParams& s, double delta_m) noexcept;
// Indentation (m) that gives force_N (N); 0 for force_N ≤ 0.
double skin_indentation_m(const SkinParams& s, double force_N) noexcept;
// Local stiffness dF/dδ (N/m) at indentation delta_m.
double skin_stiffness_N_m(const SkinParams& s, double delta_m) noexcept;

}  // namespace hapticd::device
