#pragma once
// The speed-against-accuracy presets every scene takes (SPEC §6): `paper` follows the paper
// literally, `standard` models only what the scene requires, `fast` is for quick looks and tests.

namespace demcal {

enum class Fidelity { fast, standard, paper };

}  // namespace demcal
