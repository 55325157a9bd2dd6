#pragma once
// `pellet info`: the version, the threads, every table and key a scene or a sweep file may
// have, with its type, unit, default, allowed values and meaning, and the built-in drag laws
// with their constants; plain text or the Markdown of docs/toml-reference.md.

namespace pellet::cli {

void printInfo(bool markdown, bool sweepKeys);

} // namespace pellet::cli
