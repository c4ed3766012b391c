// Heightfield generation for track elements of type `heightfield`: the procedural kinds (hill,
// noise, gravel; each deterministic per seed with its own std::mt19937) and CSV grid files.
#pragma once

#include <string>

#include "sim/track.h"

namespace ebba::sim {

// Fill hf.nx, hf.ny and hf.heights from hf.kind and its parameters (size, resolution, amplitude,
// sigma, feature_size, seed). Kind File: reads hf.file (throws InputError with file and line).
void generateHeightfield(HeightfieldElement& hf);

// A CSV grid of heights (m): one row per line, comma-separated, first row at the -y edge, first
// column at the -x edge; blank lines and lines starting with '#' are skipped. At least 2 x 2.
void readHeightCsv(const std::string& file, int& nx, int& ny, std::vector<double>& heights);

// A uniform number in [0, 1) from one draw of the generator; unlike
// std::uniform_real_distribution it is the same on every standard library.
double uniform01(std::uint32_t draw);

}  // namespace ebba::sim
