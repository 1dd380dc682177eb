// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Bed commands: prepare a bed (files, report, pictures), the paper's Fig. 3 (packing reached
/// versus settling friction, per shape) and matched beds for shape comparisons.
#include <string>
#include <vector>

#include "bed/prepare.hpp"

namespace interlock::studies {

/// JSON of a spec and of a report (also the metadata stored in bed files).
std::string bedSpecJson(const bed::BedSpec& s);
std::string bedReportJson(const bed::BedSpec& s, const bed::BedReport& r);

/// Progress printer with elapsed time and an estimate of the time left, on stderr.
bed::Progress stderrProgress(const bed::BedSpec& spec);
/// `interlock bed-tile`: nx x ny copies of the bed file `in` (bed::tileBed) written to out/bed.ilbed
/// and out/bed.json, the metadata's spec widened to the tiled box and marked "tiled".
int runBedTile(const std::string& in, int nx, int ny, const std::string& out);

/// interlock bed: prepares, writes <out>/bed.ilbed, bed.json, profile.csv, heightmap.csv,
/// section_packing.png, section_force.png and bed_*.vtk. Returns 0, or 5 if a layer missed.
/// Layer checkpoints go to out_dir/bed.ilck; with `resume` a killed run continues from it.
int runBed(const bed::BedSpec& spec, const std::string& out_dir, bool resume = false);

/// The same spec with another grain shape at the same volume-equivalent size distribution.
bed::BedSpec withShape(const bed::BedSpec& base, bed::GrainKind k);

/// Fig. 3: for each shape one loose layer, then each friction from that state; CSV + PNG.
int runFig3(const bed::BedSpec& base, const std::vector<bed::GrainKind>& shapes,
            const std::vector<double>& frictions, const std::string& out_dir);

/// Matched beds: one closed-loop bed per shape; table (CSV, JSON, Markdown) of the residuals.
int runMatched(const bed::BedSpec& base, const std::vector<bed::GrainKind>& shapes, const std::string& out_dir);

}  // namespace interlock::studies
