#pragma once
// Particles to grid: the void fraction and, through the same weights and the same filter,
// the momentum the particles exchange with the fluid (docs/fluid.md, "Void fraction").
#include "filter_modes.hpp"
#include "pellet/engine/vec3.hpp"
#include "pellet/fluid/grid.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pellet::fluid {

enum class VoidScheme { Diffusion, Centre, Divided, BigParticle, CfdemBigParticle, CfdemDivided };
VoidScheme parseVoidScheme(const std::string& name);
std::vector<std::string> voidSchemeNames();
std::string voidSchemeName(VoidScheme scheme);

struct VoidSettings {
    VoidScheme scheme = VoidScheme::Diffusion;
    bool exactDeposit = true;      ///< diffusion: exact sphere-cell overlaps, else the 29 sub-volumes
    double filterLength = 0.0;     ///< diffusion bandwidth b [m], D T = b^2 / 4 (Sun & Xiao 2015)
    int filterSteps = 2;           ///< backward-Euler steps of the filter
    double filterTolerance = 1e-4; ///< residual of each iterative filter solve, relative to the largest right-hand side
    /// The filter is solved directly, by the section's modes, up to this many cells per layer
    /// (a P x P transform per layer), and by conjugate gradients above.
    std::size_t directSectionLimit = 256;
    double bigParticleFactor = 2.0; ///< enlargement of the big-particle sphere's radius
    double cfdemPorosity = 1.0;     ///< cfdem_big_particle: cells within r porosity^(1/3) are covered
    double minVoidFraction = 0.2;   ///< clipping floor (a logged safety net)
};

/// Each particle's volume split over cells: weights of particle p are w[start[p]..start[p+1]),
/// they sum to 1 (before the filter).
struct Deposit {
    std::vector<std::uint32_t> start;
    std::vector<std::int32_t> cell;
    std::vector<double> weight;
};

class VoidFraction {
public:
    VoidFraction(const Grid& grid, const VoidSettings& settings);

    /// Maps the particles; afterwards voidFraction() holds eps per cell (clipped at the
    /// floor) and clippedCells() how many cells were clipped this time.
    void map(std::span<const Vec3> position, std::span<const double> radius);
    const std::vector<double>& voidFraction() const { return mEps; }
    /// Solid volume per cell after the filter, unclipped [m^3]; sums to the particles' volume.
    const std::vector<double>& solidVolume() const { return mSolid; }
    std::size_t clippedCells() const { return mClipped; }
    double minimum() const { return mMinimum; } ///< the smallest eps of the last map, before clipping
    /// The solid volume the clipping took out of what the fluid sees at the last map [m^3]:
    /// sum over the clipped cells of solid - (1 - min_void_fraction) V.
    double droppedVolume() const { return mDropped; }
    const Deposit& deposit() const { return mDeposit; }
    /// Whether the diffusion filter is solved directly (by the section's modes) on this grid.
    bool filtersDirectly() const { return mGrid.cellsPerLayer() <= mSettings.directSectionLimit; }
    /// Wall seconds spent depositing and filtering (volume, momentum and fields) so far.
    double depositSeconds() const { return mDepositSeconds; }
    double filterSeconds() const { return mFilterSeconds; }

    /// The iterative filter's warm starts (each solve's last solution, the next one's first
    /// guess), as named columns, so that a restart continues bitwise on grids whose sections
    /// are filtered by conjugate gradients; empty when the filter is direct.
    std::vector<std::pair<std::string, std::vector<double>>> warmStarts() const;
    /// Puts saved warm starts back (the names warmStarts() gave; a missing one starts cold).
    void restoreWarmStarts(const std::vector<std::pair<std::string, std::vector<double>>>& columns);

    /// Spreads one vector per particle (a force) over cells with the same weights and filter
    /// as the volume; the cell sum equals the particle sum to round-off.
    void spread(std::span<const Vec3> perParticle, std::vector<Vec3>& perCell);
    /// The same for a scalar per particle (the drag coefficients K, for the implicit drag).
    void spread(std::span<const double> perParticle, std::vector<double>& perCell);

    /// The adjoint of spread(): a per-cell field as the particles should sample it, so that
    /// sum_p V_p field(x_p) equals sum_c (solid volume)_c field_c and a force taken through a
    /// field (the pressure gradient) balances the fluid's share exactly (docs/fluid.md). The
    /// identity for the unfiltered schemes; for "diffusion", the filter applied to the field
    /// as a concentration (the filter's transpose).
    void adjoint(std::vector<Vec3>& field);

    /// The layer totals of spread() (per layer, [N]) and the adjoint of a field uniform over
    /// each layer (one value per layer), by the filter's 1D form: the region is prismatic
    /// (every column spans all layers with one open area, and a vertical face's open fraction
    /// is its cells'), so the layer sums of the 3D filter obey the same backward-Euler steps
    /// in 1D exactly (docs/fluid.md, "Layered models"). For the plug and axial models, which
    /// read layer totals and return layer-uniform gradients.
    void spreadLayers(std::span<const Vec3> perParticle, std::vector<Vec3>& perLayer);
    void adjointLayers(std::vector<Vec3>& perLayerField);

private:
    struct Window {
        int first = 0, last = -1; ///< layers of the filter's window
    };
    Window window() const;
    /// filterSteps backward-Euler steps of the 1D filter on per-layer concentrations.
    void filterLayers(std::vector<Vec3>& concentration, Window w);
    void depositParticle(const Vec3& x, double r);
    /// Adds each particle's volume to its cells with the deposit's weights.
    void addSolid(std::span<const double> radius);
    /// Point deposits (divided, big_particle) are the final void fraction: a cell they
    /// fill beyond random close packing (solid fraction 0.64), such as a small cell cut by the
    /// wall, holds a share of the particles' drag that the little fluid left in it cannot
    /// balance within a fluid step (the fluid blew up so, docs/fluid.md). Each particle's weight
    /// in such a cell is scaled so that the cell is just packed, and the freed share goes to the
    /// particle's other cells in proportion (into their face neighbours when all are packed);
    /// up to 32 passes, since a freed share can fill another cell. The weights still sum to 1.
    /// The centre scheme, one cell per particle by definition, is left as it is.
    void relieveOverfullCells(std::span<const double> radius);
    template <class T> struct WarmStart;
    template <class T> void filter(std::vector<T>& amount, WarmStart<T>& guess);
    void filterByModes(std::span<double> amount, std::size_t c0);
    void filterByModes(std::span<Vec3> amount, std::size_t c0);
    template <class T> void spreadAmount(std::span<const T> perParticle, std::vector<T>& perCell, WarmStart<T>& guess);

    const Grid& mGrid;
    VoidSettings mSettings;
    std::vector<Vec3> mUnitPoints; // equal-volume points of the unit sphere (divided, big)
    Deposit mDeposit;
    std::vector<double> mSolid, mEps;
    /// The cells [first, second) the last map's deposit and filter may have touched (its window).
    std::pair<std::size_t, std::size_t> mTouched{0, 0};
    std::vector<double> mScale; ///< per cell, relieveOverfullCells' scaling of the weights
    std::size_t mClipped = 0;
    double mDropped = 0.0;
    std::vector<std::int32_t> mCovered; ///< cfdem_big_particle's cells of one particle
    double mMinimum = 1.0;
    double mDepositSeconds = 0.0, mFilterSeconds = 0.0;
    // Each filter step's last solution, the next solve's first guess (the bed moves little
    // between fluid steps): one set for the volume, one for the momentum.
    template <class T> struct WarmStart {
        std::size_t first = 0, count = 0;
        std::vector<std::vector<T>> steps;
    };
    WarmStart<double> mWarmVolume, mWarmCoefficient;
    WarmStart<Vec3> mWarmMomentum, mWarmField;
    struct SectionStencil {
        std::vector<std::array<std::uint32_t, 4>> lateral; ///< -x, +x, -y, +y within the layer
        std::vector<std::array<double, 4>> weight;
        std::vector<double> vertical;                         ///< to the layers below and above
        std::array<std::vector<double>, 3> diag, inverseDiag; ///< interior, end, lone layer
    };
    const SectionStencil& sectionStencil();
    SectionStencil mStencil;
    SectionModes mModes;                                 ///< the direct solve's section modes (when used)
    LayerSolver mModeSolver, mLayerSolver;               ///< the direct 3D solve's, and the 1D filter's
    std::vector<double> mModeAmplitudes, mModeComponent; ///< per (layer, mode); one component per cell
    std::vector<double> mInverseDiag; ///< the preconditioner over the window starting at cell mInverseDiagFirst
    std::size_t mInverseDiagFirst = 0;
    // The conjugate-gradient vectors, kept to spare the allocations.
    template <class T> struct Buffers {
        std::vector<T> conc, r, z, p, ap, rhs;
    };
    Buffers<double> mScalarBuffers;
    Buffers<Vec3> mVectorBuffers;
    template <class T> Buffers<T>& buffers()
    {
        if constexpr (std::is_same_v<T, double>)
            return mScalarBuffers;
        else
            return mVectorBuffers;
    }
};

} // namespace pellet::fluid
