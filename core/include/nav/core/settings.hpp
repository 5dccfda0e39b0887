#pragma once
/// @file settings.hpp
/// How a settings struct declares its configuration keys beside its fields: a member
///
///     template <class V>
///     void visitSettings(V& v) {
///       NAV_SETTING(v, noise_dps);   // a number, flag or count: the key "noise_dps"
///       NAV_SETTING(v, drift);       // a group: its own keys, each as "drift.<key>"
///     }
///
/// names each field once, by the field itself, so a key and its field cannot drift apart, and a
/// new field without a key is found by scripts/check_config_keys.py. The visitor is called as
/// `v(name, field)` for each. fusion/config_keys.cpp walks EngineConfig with it.

/// Calls `visitor` with the field's name and the field.
#define NAV_SETTING(visitor, field) (visitor)(#field, field)
