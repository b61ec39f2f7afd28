//! FOM names to Rust identifiers: tokenising, case conversion, keyword and digit safety,
//! and per-scope collision resolution.
//!
//! FOM names are `xs:NCName`s written in several house styles at once (`HLAobjectRoot`,
//! `Entity_Type-Kind`, `40km`, `RPRunsignedInteger16BE`), so a generic case converter
//! splits them badly (`HLAobjectRoot` -> `hl_aobject_root`). The splitter here knows the
//! acronym prefixes that real FOMs glue to a lowercase word.

use std::collections::BTreeSet;

/// Acronyms that FOMs glue directly to a following lowercase word (`HLAobjectRoot`,
/// `RTIobjectId`, `ECEFx`, `SGmultiplayerProperty`, `ASNrucGrid`). Longest first so that
/// peeling is greedy.
const ACRONYMS: &[&str] = &[
    "ASCII", "NETN", "ECEF", "HLA", "RTI", "RPR", "ASN", "DIS", "FOM", "MOM", "SOM", "MIM", "UAV", "GPS",
    "UTC", "SG",
];

/// Keywords that cannot be raw identifiers; they get a trailing `_` instead.
const NOT_RAW: &[&str] = &["self", "Self", "super", "crate", "extern", "_"];

/// Strict, reserved and edition-2024 keywords.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern", "false",
    "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
    "return", "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "abstract", "become", "box", "do", "final", "macro", "override", "priv", "typeof", "unsized",
    "virtual", "yield", "try",
];

/// Splits a FOM name into words. Separators (`_`, `-`, `.`, anything not alphanumeric)
/// end a word; so does a lowercase letter or digit followed by an uppercase letter. An
/// uppercase run followed by lowercase is split after any known acronym prefixes, and
/// otherwise before its last letter (`XMLHttp` -> `XML`, `Http`).
pub fn words(name: &str) -> Vec<String> {
    let mut out = Vec::new();
    for chunk in name.split(|c: char| !c.is_alphanumeric()).filter(|c| !c.is_empty()) {
        split_chunk(chunk, &mut out);
    }
    out
}

fn split_chunk(chunk: &str, out: &mut Vec<String>) {
    let chars: Vec<char> = chunk.chars().collect();
    let mut word = String::new();
    let mut i = 0;
    while let Some(&c) = chars.get(i) {
        if c.is_uppercase() {
            let start = i;
            while chars.get(i).is_some_and(|c| c.is_uppercase()) {
                i += 1;
            }
            let run: String = chars.get(start..i).unwrap_or_default().iter().collect();
            let followed_by_lower = chars.get(i).is_some_and(|c| c.is_lowercase());
            // A word in progress (lowercase or digits) ends where an uppercase run begins.
            if !word.is_empty() {
                out.push(std::mem::take(&mut word));
            }
            if !followed_by_lower {
                word = run;
                continue;
            }
            let mut rest = run.as_str();
            while let Some(a) = ACRONYMS.iter().find(|a| rest.starts_with(**a)) {
                out.push((*a).to_string());
                rest = &rest[a.len()..];
            }
            // The last capital of an unknown run starts the next word (`XMLHttp`).
            let mut rest_chars: Vec<char> = rest.chars().collect();
            let last = rest_chars.pop();
            if !rest_chars.is_empty() {
                out.push(rest_chars.into_iter().collect());
            }
            word = last.map(String::from).unwrap_or_default();
        } else {
            word.push(c);
            i += 1;
        }
    }
    if !word.is_empty() {
        out.push(word);
    }
}

fn capitalised(word: &str) -> String {
    let mut cs = word.chars();
    match cs.next() {
        Some(first) => first.to_uppercase().chain(cs.flat_map(char::to_lowercase)).collect(),
        None => String::new(),
    }
}

/// `UpperCamelCase` for types, classes and enum variants; keyword- and digit-safe.
pub fn camel(name: &str) -> String {
    let mut s = String::new();
    for w in words(name) {
        // Two digit runs would fuse (`A1`, `2b` -> `A12b`); keep them apart.
        if s.ends_with(|c: char| c.is_ascii_digit()) && w.starts_with(|c: char| c.is_ascii_digit()) {
            s.push('_');
        }
        s.push_str(&capitalised(&w));
    }
    safe(s, "Unnamed")
}

/// `snake_case` for fields and functions; keyword- and digit-safe.
pub fn snake(name: &str) -> String {
    let s = words(name).iter().map(|w| w.to_lowercase()).collect::<Vec<_>>().join("_");
    safe(s, "unnamed")
}

/// `SCREAMING_SNAKE_CASE` for constants; digit-safe (no upper-case keywords exist).
pub fn screaming(name: &str) -> String {
    let s = words(name).iter().map(|w| w.to_uppercase()).collect::<Vec<_>>().join("_");
    safe(s, "UNNAMED")
}

fn safe(s: String, empty: &str) -> String {
    if s.is_empty() {
        return empty.to_string();
    }
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        return format!("_{s}");
    }
    if NOT_RAW.contains(&s.as_str()) {
        return format!("{s}_");
    }
    if KEYWORDS.contains(&s.as_str()) {
        return format!("r#{s}");
    }
    s
}

/// The identifier without a raw prefix, e.g. to derive a constant name from a field.
pub fn unraw(ident: &str) -> &str {
    ident.strip_prefix("r#").unwrap_or(ident)
}

/// One Rust namespace (a module's types, a struct's fields, an enum's variants). Names are
/// claimed in FOM declaration order, so the result is deterministic; a clash is resolved
/// with a suffix and recorded for the build warning.
#[derive(Debug, Default)]
pub struct Scope {
    taken: BTreeSet<String>,
}

impl Scope {
    /// A scope in which `reserved` (generated helper names) are already taken.
    pub fn with_reserved(reserved: &[&str]) -> Self {
        Scope { taken: reserved.iter().map(|s| (*s).to_string()).collect() }
    }

    /// Claims `wanted` if free; otherwise `wanted` + `sep` + the first of `suffix`,
    /// 2, 3, ... that is free.
    pub fn claim(&mut self, wanted: &str, sep: &str, suffix: Option<&str>) -> String {
        let mut candidate = wanted.to_string();
        if let Some(sfx) = suffix.filter(|_| self.taken.contains(&candidate)) {
            candidate = join_suffix(wanted, sep, sfx);
        }
        let mut n = 2u32;
        while self.taken.contains(&candidate) {
            candidate = join_suffix(wanted, sep, &n.to_string());
            n += 1;
        }
        self.taken.insert(candidate.clone());
        candidate
    }
}

fn join_suffix(wanted: &str, sep: &str, suffix: &str) -> String {
    // `r#type` + `_2` must become `type_2`, which is no keyword.
    format!("{}{sep}{suffix}", unraw(wanted))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acronym_prefixes_split_before_the_lowercase_word() {
        assert_eq!(snake("HLAobjectRoot"), "hla_object_root");
        assert_eq!(camel("HLAobjectRoot"), "HlaObjectRoot");
        assert_eq!(snake("HLAprivilegeToDeleteObject"), "hla_privilege_to_delete_object");
        assert_eq!(snake("RTIobjectId"), "rti_object_id");
        assert_eq!(snake("SGmultiplayerProperty10001"), "sg_multiplayer_property10001");
        assert_eq!(snake("ECEFx"), "ecef_x");
        assert_eq!(snake("ASNrucGrid"), "asn_ruc_grid");
        assert_eq!(camel("HLAASCIIstring"), "HlaAsciiString");
        assert_eq!(camel("RPRunsignedInteger16BE"), "RprUnsignedInteger16Be");
        assert_eq!(camel("HLAReport"), "HlaReport");
    }

    #[test]
    fn unknown_uppercase_runs_keep_the_last_capital_for_the_next_word() {
        assert_eq!(snake("XMLHttpRequest"), "xml_http_request");
        assert_eq!(snake("GPSENSOR"), "gpsensor");
        assert_eq!(camel("WxNotifyNEXRAD-II"), "WxNotifyNexradIi");
    }

    #[test]
    fn keywords_become_raw_or_suffixed() {
        assert_eq!(snake("type"), "r#type");
        assert_eq!(snake("Type"), "r#type");
        assert_eq!(snake("Move"), "r#move");
        assert_eq!(snake("gen"), "r#gen");
        assert_eq!(snake("self"), "self_");
        assert_eq!(camel("Self"), "Self_");
        assert_eq!(snake("crate"), "crate_");
        // CamelCase variants named like keywords are ordinary identifiers.
        assert_eq!(camel("True"), "True");
        assert_eq!(camel("Static"), "Static");
        assert_eq!(camel("type"), "Type");
    }

    #[test]
    fn leading_digits_get_an_underscore() {
        assert_eq!(camel("40km"), "_40km");
        assert_eq!(snake("80lm"), "_80lm");
        assert_eq!(snake("1"), "_1");
        assert_eq!(screaming("300"), "_300");
        assert_eq!(camel("A1-2b"), "A1_2b");
    }

    #[test]
    fn separators_are_word_boundaries_so_spellings_can_coincide() {
        assert_eq!(camel("Entity_Type-Kind"), camel("Entity_Type_Kind"));
        assert_eq!(camel("Abbreviated_Command_and_Control"), camel("AbbreviatedCommandAndControl"));
        assert_eq!(camel("---"), "Unnamed");
        assert_eq!(screaming("HLAobjectRoot"), "HLA_OBJECT_ROOT");
    }

    #[test]
    fn scope_resolves_clashes_deterministically() {
        let mut s = Scope::with_reserved(&["Unknown"]);
        assert_eq!(s.claim("EntityTypeKind", "_", Some("10006")), "EntityTypeKind");
        assert_eq!(s.claim("EntityTypeKind", "_", Some("10006")), "EntityTypeKind_10006");
        assert_eq!(s.claim("EntityTypeKind", "_", Some("10006")), "EntityTypeKind_2");
        assert_eq!(s.claim("Unknown", "_", None), "Unknown_2");
        let mut f = Scope::default();
        assert_eq!(f.claim("r#type", "_", None), "r#type");
        assert_eq!(f.claim("r#type", "_", None), "type_2");
    }
}
