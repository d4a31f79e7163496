#pragma once
// Section and planform geometry for the thesis' flowfields (thesis sections 3.1.2, 3.1.3;
// shared facts in docs/geometry.md): the NACA 23012 and GLC-305 sections, a synthetic two-horn
// glaze ice shape, and the GLC-305 swept-wing planform. Unit-chord sections; the mesher scales.
#include <array>
#include <vector>

namespace icetraj::flowgen {

using Point2 = std::array<double, 2>;

/// A closed section contour in unit-chord coordinates (x/c, y/c): leading edge near (0, 0),
/// trailing edge at x/c = 1. Ordered from the trailing edge along the UPPER surface to the leading
/// edge and back along the LOWER surface to the trailing edge (counterclockwise seen from +z);
/// the trailing-edge point appears once (the contour closes on itself, sharp trailing edge).
struct Section {
  std::vector<Point2> points;
  int trailing_edge = 0;  // index of the trailing-edge point (0 by the ordering above)
  int leading_edge = 0;   // index of the leading-edge point (smallest x; for naca23012() the mean
                          // line's origin (0, 0), 0.0007 chord behind the cambered nose's smallest x)
};

/// NACA 23012 (five-digit "230" mean line, 12% thickness, closed trailing edge -0.1036),
/// surface points placed normal to the mean line, cosine-spaced, `points_per_side` per surface.
Section naca23012(int points_per_side = 120);

/// GLC-305 from its published coordinates (copied into the repository with their source),
/// trailing edge closed at its mid point.
Section glc305();

/// A synthetic two-horn glaze ice shape, representative of a 22.5-minute glaze accretion
/// (LEWICE output is not public: this is NOT LEWICE). Horns grow along directions at
/// +-horn_angle from the chord line, out from the leading-edge region; the ice is the union of
/// the clean section and the horned cap, so the result is again one closed contour.
/// The ice is laid along the outward normals of the clean contour (geometry.cpp says how), so
/// each horn stands on the clean surface where that surface faces the horn direction.
struct GlazeIce {
  double horn_height = 0.035;    // horn length, fraction of the chord (upper horn)
  double lower_horn_height = 0.025;  // lower horn length, fraction of the chord
  double horn_angle_deg = 35;    // upper horn direction above the chord line (deg)
  double lower_horn_angle_deg = 30;  // lower horn direction below the chord line (deg)
  double spread = 0.03;          // extent of the iced region along each surface (x/c) from the LE
  double horn_width = 0.012;     // horn thickness at its base (fraction of chord)
  double base_thickness = 0.006; // ice thickness between the horns (stagnation region), fraction of chord
};
/// Throws icetraj::InputError for parameters that do not give one simple closed contour.
Section addGlazeIce(const Section& clean, const GlazeIce& ice);

/// Signed area of the contour (shoelace), unit chord: positive when counterclockwise.
double signedArea(const Section& section);

/// The GLC-305 swept wing (thesis 3.1.3): streamwise sections, linear twist about the leading edge.
struct Planform {
  double semispan = 60 * 0.0254;      // m
  double root_chord = 25.2 * 0.0254;  // m
  double tip_chord = 10.08 * 0.0254;  // m
  double le_sweep_deg = 28;
  double root_twist_deg = 0;
  double tip_twist_deg = -4;          // washout (nose down)
  /// Leading edge (x, y, z) and chord at span station z in [0, semispan], airplane axes
  /// (x downstream, y up, z spanwise), root leading edge at the origin.
  std::array<double, 3> leadingEdge(double z) const;
  double chord(double z) const;
  double twistDeg(double z) const;
  /// The unit-chord section point p at span station z in airplane axes: scaled by chord(z),
  /// rotated nose-up by twistDeg(z) about the leading edge (negative twist: trailing edge up).
  std::array<double, 3> sectionPoint(double z, const Point2& p) const;
  /// Derived planform facts (thesis 3.1.3 quotes them: TE sweep 15.6 deg, 7.3 ft^2, MAC 18.72 in
  /// at 25.74 in from the root).
  double trailingEdgeSweepDeg() const;
  double area() const;                   // half wing, m^2
  double meanAerodynamicChord() const;   // m
  double meanAerodynamicChordStation() const;  // m from the root
};

}  // namespace icetraj::flowgen
