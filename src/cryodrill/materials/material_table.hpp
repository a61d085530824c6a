// Materials (constants per material) and the pair table (constants per pair of
// materials, mixed once). Bodies that are not particles (walls, later the tool)
// are materials too: a body of infinite radius and mass with its own E and k.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cryodrill {

// Specific heat, either constant or a table c(T) interpolated linearly in T and
// held constant beyond its ends.
struct HeatCapacity {
  double constant_j_kgk = 200.0;
  std::vector<std::pair<double, double>> table;  // (temperature K, c J/kgK), T ascending

  double at(double temperature_k) const;
};

struct Material {
  std::string name;
  double density_kg_m3 = 3000.0;
  double shear_modulus_pa = 4.0e7;
  double poisson_ratio = 0.25;
  double conductivity_w_mk = 2.1;
  // The shear modulus at which contacts conduct, when it is not
  // shear_modulus_pa (0): a contact's conductance takes the radius a Hertz
  // contact under the same force has at this modulus. A material softened for
  // a longer step (the step grows as G^-1/2, a as G^-1/3) thereby keeps the
  // conductances, and so the bed's ETC, of the stiffer one (LIGGGHTS' "area
  // correction"; docs/model.md).
  double conduction_shear_modulus_pa = 0.0;
  HeatCapacity heat_capacity;

  double youngs_modulus_pa() const { return 2.0 * shear_modulus_pa * (1.0 + poisson_ratio); }
  // The material as it conducts: conduction_shear_modulus_pa in place of shear_modulus_pa.
  Material as_conducting() const;
};

// Declared contact behaviour of one pair of materials.
struct PairProperties {
  double friction = 0.5;
  double restitution = 0.5;
  double rolling_friction = 0.0;
};

// Everything the contact and heat laws need about a pair of materials.
struct PairConstants {
  double effective_youngs_pa = 0.0;   // E* = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)
  double effective_shear_pa = 0.0;    // G* = 1/(2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j)
  double stiffness_ratio_sqrt = 0.0;  // sqrt(S_t/S_n) = sqrt(4 G*/E*), for the tangential damper
  double friction = 0.0;              // Coulomb coefficient mu
  double damping_beta = 0.0;          // ln e / sqrt(ln^2 e + pi^2), <= 0
  double rolling_friction = 0.0;      // dimensionless mu_r of the constant-torque model
  double conductivity_w_mk = 0.0;     // harmonic mean 2 k_i k_j / (k_i + k_j)
  double heat_radius_scale = 1.0;     // (E*/E*_c)^(1/3), E*_c of Material::as_conducting()
  bool declared = false;              // an [[interaction]] exists for this pair

  // What multiplies 2 a (a the mechanical contact radius) in a contact's
  // conductance H: the harmonic mean k, times the radius correction.
  double conduction_w_mk() const { return conductivity_w_mk * heat_radius_scale; }
};

class MaterialTable {
 public:
  // Adds a material and returns its index. Names must be unique (checked by the caller).
  int add(Material material);
  // Declares the contact behaviour of a pair (either order) and mixes its constants.
  void set_pair(int a, int b, const PairProperties& properties);

  int size() const { return static_cast<int>(materials_.size()); }
  int find(const std::string& name) const;  // -1 if absent
  const Material& operator[](int index) const { return materials_[index]; }
  const PairConstants& pair(int a, int b) const { return pairs_[a * size() + b]; }

 private:
  std::vector<Material> materials_;
  std::vector<PairConstants> pairs_;  // size() x size(), symmetric
};

// Mixing rules, exposed for tests.
double effective_youngs_modulus(const Material& a, const Material& b);
double effective_shear_modulus(const Material& a, const Material& b);
double damping_beta_from_restitution(double restitution);
double harmonic_mean(double a, double b);

}  // namespace cryodrill
