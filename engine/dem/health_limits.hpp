// The health check's default limit, shared by the DEM system and the scene
// description (run.max_overlap) so that the two cannot drift apart.
#pragma once

namespace granseg {

// Largest overlap of a contact over the smaller radius before a run stops.
// Sound runs measured 0.13 % (thin 3D incline) to 3 % (2D tumbler at
// d_t/d = 8); a quarter means the contacts are too soft for their load (a
// deep 2D bed of small disks at the paper's t_c) or the run has gone unstable.
inline constexpr double default_max_overlap = 0.25;

}  // namespace granseg
