#include "pellet/fluid/drag.hpp"

#include "drag/beetstra.hpp"
#include "drag/di_felice.hpp"
#include "drag/ergun.hpp"
#include "drag/gidaspow.hpp"
#include "drag/gidaspow_cfdem.hpp"
#include "drag/koch_hill.hpp"
#include "drag/richardson_zaki.hpp"
#include "drag/rong.hpp"
#include "drag/schiller_naumann.hpp"
#include "drag/tang.hpp"
#include "drag/tenneti.hpp"
#include "drag/wen_yu.hpp"

#include <algorithm>
#include <dlfcn.h>
#include <stdexcept>

namespace pellet::fluid {

namespace {

/// A law with constants declares them (Law::constants) and takes their values.
template <class Law>
concept HasConstants = requires
{
    Law::constants;
};

template <class Law> void evaluateBatch(const pellet_drag_batch* b, const double* values)
{
    for (std::size_t k = 0; k < b->n; ++k) {
        if constexpr (HasConstants<Law>)
            b->fhat[k] = Law::fhat(b->void_fraction[k], b->reynolds[k], values);
        else
            b->fhat[k] = Law::fhat(b->void_fraction[k], b->reynolds[k]);
    }
}

template <class Law> DragLaw builtin()
{
    DragLaw law{Law::name, Law::doc, {}, {}, &evaluateBatch<Law>, nullptr};
    if constexpr (HasConstants<Law>)
        for (const DragConstant& c : Law::constants) law.constants.push_back(c), law.values.push_back(c.fallback);
    return law;
}

} // namespace

const std::vector<DragLaw>& builtinDragLaws()
{
    using namespace drag;
    static const std::vector<DragLaw> laws = [] {
        std::vector<DragLaw> v{builtin<Beetstra>(),       builtin<DiFelice>(),      builtin<Ergun>(),
                               builtin<Gidaspow>(),       builtin<GidaspowCfdem>(), builtin<KochHill>(),
                               builtin<RichardsonZaki>(), builtin<Rong>(),          builtin<SchillerNaumann>(),
                               builtin<Tang>(),           builtin<Tenneti>(),       builtin<WenYu>()};
        std::sort(v.begin(), v.end(), [](const DragLaw& a, const DragLaw& b) { return a.name < b.name; });
        return v;
    }();
    return laws;
}

const DragLaw* findDragLaw(const std::string& name)
{
    for (const auto& law : builtinDragLaws())
        if (law.name == name) return &law;
    return nullptr;
}

std::vector<std::string> dragLawNames()
{
    std::vector<std::string> names;
    for (const auto& law : builtinDragLaws()) names.push_back(law.name);
    return names;
}

DragLaw loadDragLibrary(const std::filesystem::path& file)
{
    const std::string where = file.string() + ": drag library: ";
    if (!std::filesystem::exists(file)) throw std::runtime_error(where + "no such file");
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw std::runtime_error(where + "cannot be loaded: " + dlerror());
    std::shared_ptr<void> lib(handle, [](void* h) { dlclose(h); });
    auto symbol = [&](const char* name) {
        void* s = dlsym(handle, name);
        if (!s)
            throw std::runtime_error(where + "missing symbol '" + name + "' (a drag library exports " +
                                     PELLET_DRAG_SYMBOL_VERSION + ", " + PELLET_DRAG_SYMBOL_NAME + " and " +
                                     PELLET_DRAG_SYMBOL_EVALUATE + ", see pellet/fluid/drag_abi.h)");
        return s;
    };
    const auto version = reinterpret_cast<pellet_drag_abi_version_fn>(symbol(PELLET_DRAG_SYMBOL_VERSION))();
    if (version < PELLET_DRAG_ABI_OLDEST_VERSION || version > PELLET_DRAG_ABI_VERSION)
        throw std::runtime_error(where + "built for drag ABI version " + std::to_string(version) +
                                 ", this pellet loads versions " + std::to_string(PELLET_DRAG_ABI_OLDEST_VERSION) +
                                 " to " + std::to_string(PELLET_DRAG_ABI_VERSION) +
                                 "; rebuild the library against this pellet");
    const char* name = reinterpret_cast<pellet_drag_name_fn>(symbol(PELLET_DRAG_SYMBOL_NAME))();
    auto evaluate = reinterpret_cast<pellet_drag_evaluate_fn>(symbol(PELLET_DRAG_SYMBOL_EVALUATE));
    DragLaw law{name ? name : file.stem().string(),
                "user library " + file.filename().string(),
                {},
                {},
                [evaluate](const pellet_drag_batch* b, const double* values) {
                    pellet_drag_batch withConstants = *b;
                    withConstants.constants = values;
                    evaluate(&withConstants);
                },
                lib};
    if (void* declared = version >= 2 ? dlsym(handle, PELLET_DRAG_SYMBOL_CONSTANTS) : nullptr) {
        std::size_t count = 0;
        const pellet_drag_constant* c = reinterpret_cast<pellet_drag_constants_fn>(declared)(&count);
        if (count > 0 && !c)
            throw std::runtime_error(where + "declares " + std::to_string(count) + " constants but returns none");
        for (std::size_t k = 0; k < count; ++k) {
            const pellet_drag_constant& d = c[k];
            if (!d.name || !(d.min <= d.fallback && d.fallback <= d.max))
                throw std::runtime_error(where + "constant " + std::to_string(k + 1) +
                                         (d.name ? std::string(" '") + d.name + "'" : std::string(" (no name)")) +
                                         ": its value must lie within its range [min, max]");
            law.constants.push_back({d.name, d.doc ? d.doc : "", d.fallback, d.min, d.max});
            law.values.push_back(d.fallback);
        }
    }
    return law;
}

double evaluateFhat(const DragLaw& law, double eps, double re, double diameter, double fluidDensity,
                    double fluidViscosity)
{
    double out = 0.0;
    const pellet_drag_batch b{1, &eps, &re, &diameter, fluidDensity, fluidViscosity, &out, nullptr};
    law.evaluate(&b);
    return out;
}

} // namespace pellet::fluid
