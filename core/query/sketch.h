// A drawn stick figure (METHOD §4) and the candidate keys it stands for.
//
// Sketch coordinates: x to the viewer's right, y up; the figure faces the
// viewer, so a drawn bone (dx, dy) has a left component dx and an up component
// dy in the body's frontal plane. Depth is lost, so each drawn bone stands for
// the half great circle of 3D directions whose frontal projection it is.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "features/index_config.h"
#include "features/part_keys.h"
#include "rig/roles.h"

namespace posesketch {

struct Sketch {
    std::array<std::optional<glm::dvec2>, kRoleCount> joints;  // by Role, y up

    // The drawn 2D direction of a bone, if both its joints are given.
    std::optional<glm::dvec2> bone(Bone b) const;
    // A part is constrained when all of its joints are drawn.
    bool constrained(Part p) const;
    // A part is incomplete when some of its joints are drawn but not all: it
    // constrains nothing, and the search says so.
    bool incomplete(Part p) const;
};

// The drawing's left-right mirror (METHOD §7): every left joint moved to its
// right counterpart and the other way round, x negated.
Sketch mirror_sketch(const Sketch& sketch);

// Where a drawing is seen from (METHOD §7): view_deg ψ about the up axis (0
// the front, 90 the performer's left side, 180 the back), and every view
// within tolerance_deg of it.
struct SketchView {
    double view_deg = 0.0;
    double tolerance_deg = 0.0;
};

struct SketchParseOptions {
    bool canvas_coordinates = false;  // y grows downward (an HTML canvas)
};

// Parses {"head": [x, y], ...}. Throws std::invalid_argument with a message
// naming the problem: not JSON, not an object, unknown joint name, a value
// that is not [x, y], a coordinate that is not a finite number, a bone of zero
// length, nothing to match (no part fully drawn).
Sketch parse_sketch_json(const std::string& json_text, const SketchParseOptions& options = {});

// The JSON parse_sketch_json reads back to exactly this sketch: the drawn
// joints in role order, {"pelvis":[x,y],...}, y up, each number in its
// shortest round-trip form (-0 as 0, which no bone direction tells apart
// from it). Throws std::invalid_argument for a coordinate
// that is not finite.
std::string sketch_to_json(const Sketch& sketch);

// A part has (cells of bone 1) x (cells of bone 2) candidate keys, one lookup
// each; beyond this many the index's cells are too fine for the tolerance.
constexpr std::size_t kMaxCandidateKeys = 250000;

// Every key a drawn part may have in the index: every cell crossed by each
// bone's half great circle of directions, widened by tolerance_deg on both
// sides of the drawn direction; the product over the part's two bones, with
// the part's cells and polar cap (config.polar_cap_for(part)), as part_key
// keys it. Sorted, without duplicates; empty when the part is not
// constrained. Throws std::invalid_argument beyond kMaxCandidateKeys.
std::vector<PartKey> candidate_keys(const Sketch& sketch, Part part, const IndexConfig& config,
                                    double tolerance_deg, const SketchView& view = {});

// The cells (θ cell, φ cell) one drawn 2D bone direction (left, up) may fall
// in: every cell that holds a 3D direction whose frontal projection lies
// within tolerance_deg of the drawn one (the whole wedge between the half
// circles of the direction turned by -tolerance and +tolerance), computed
// exactly (sketch.cpp). Seen from view ψ the set is the frontal one turned by
// ψ about the up axis (θ + ψ); over a range of views, every cell some view of
// the range reaches. Cells count as closed: one that only touches that set
// on an edge, at a pole or at the front/back point is included. The polar cell
// (horizontal index = horizontal_cell_count) comes in when the cap is on and
// the set reaches into it. Sorted. Throws std::invalid_argument for a zero or
// non-finite direction or a tolerance outside [0, 180].
std::vector<std::array<int, 2>> candidate_cells(glm::dvec2 drawn, const BoneCells& cells,
                                                double polar_cap_deg, double tolerance_deg,
                                                const SketchView& view = {});

}  // namespace posesketch
