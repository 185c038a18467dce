// The energy budget of one step (docs/stability.md, "Energy balance"). In inertia-free flow the power the
// imposed shear puts in, σ_xy γ̇ V, leaves as dissipation (solvent, Stokes drag, lubrication, frictional slip)
// or is stored in the contact and repulsion laws. The step's force balance makes that split exact for the
// forces it balanced (the linearised end-of-step forces); the stored energy is a function of the positions
// alone. Comparing the two over a run measures the energy the step's linearisation creates or destroys.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <vector>

#include "assembly/assembler.hpp"
#include "engine/stress.hpp"

namespace stribeck {

// Rates of one step, in F_r a γ0, from the system the step solved and its velocity V'.
struct EnergyRates {
  double input = 0;        // σ_xy γ̇ V, σ the total stress (solvent included)
  double solvent = 0;      // 2η0 E∞:E∞ V = η0 γ̇² V
  double drag = 0;         // V'ᵀ R_self V'
  double lubrication = 0;  // Σ_pairs (V' + V_E)ᵀ R_pair (V' + V_E)
  double normal = 0;       // Σ -F_n · U over the normal laws, U the total pair velocity: power stored by them
  double spring = 0;       // the same for the tangential springs of sticking contacts
  double slip = 0;         // the same for sliding contacts: F_t · w, the frictional slip work rate
  long sliding_contacts = 0;
  long negative_slips = 0;  // sliding contacts whose slip work rate is negative (friction doing work)
  double least_slip = std::numeric_limits<double>::infinity();  // the smallest contact slip work rate
  double dissipation() const { return solvent + drag + lubrication + slip; }
  // input − dissipation − stored power: zero up to the solve's residual and the O(h/a) offset of a tangential
  // force's lever arm (a_i + a_j against the centre distance r).
  double imbalance() const { return input - dissipation() - normal - spring; }
};

EnergyRates energy_rates(const Assembler& assembler, const Eigen::VectorXd& velocity, const std::vector<double>& radii,
                         const StressBreakdown& stress, double volume, double shear_rate);

// The stored energy of the conservative laws at the assembler's pairs and positions (the start of its step): each
// component's PairInteraction::stored_energy, the springs' |F_t|²/(2 k_t) of the forces as assembled included.
double stored_energy(const Assembler& assembler);

}  // namespace stribeck
