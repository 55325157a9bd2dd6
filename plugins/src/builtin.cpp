#include "pellet/plugins/builtin.hpp"

#include "builtin_parts.hpp"

namespace pellet {

void registerBuiltinPlugins(Registry& r)
{
    registerGravity(r);
    registerInsertion(r);
    registerHdf5Output(r);
    registerCheckpoint(r);
}

const char* pelletVersion() { return PELLET_VERSION; }

} // namespace pellet
