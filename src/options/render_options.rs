//! The rendering options common to rtrace and rpict (`rtrace-rpict-cli.md`
//! §2.2), parsed into [`RenderOptions`] exactly as Radiance's getrenderopt.

use super::args::{atof, atoi, expect, toggle};
use super::expand::word_file;
use crate::render::options::ModifierList;
use crate::render::RenderOptions;
use crate::{Color, Error, Result};

/// Try the option at `words[at]` as a rendering option. `Ok(Some(n))`: it
/// was one and took `n` value words; `Ok(None)`: not a rendering option
/// (the caller tries its own); `Err`: a rendering option with bad values.
pub fn parse_render_option(
    words: &[String],
    at: usize,
    opts: &mut RenderOptions,
) -> Result<Option<usize>> {
    let word = words[at].as_str();
    let b = word.as_bytes();
    if b.len() < 2 || b[0] != b'-' {
        return Ok(None);
    }
    let second = b.get(2).copied().unwrap_or(0);
    let float = |field: &mut f64| -> Result<Option<usize>> {
        expect(words, at, 3, "f")?;
        *field = atof(&words[at + 1]);
        Ok(Some(1))
    };
    let int = |field: &mut i32| -> Result<Option<usize>> {
        expect(words, at, 3, "i")?;
        *field = atoi(&words[at + 1]);
        Ok(Some(1))
    };
    let color = |field: &mut Color| -> Result<Option<usize>> {
        expect(words, at, 3, "fff")?;
        *field = Color::new(atof(&words[at + 1]), atof(&words[at + 2]), atof(&words[at + 3]));
        Ok(Some(3))
    };
    let flag = |field: &mut bool, name_len: usize| -> Result<Option<usize>> {
        *field = toggle(word, &word[name_len..], *field)?;
        Ok(Some(0))
    };
    match (b[1], second) {
        (b'u', _) => flag(&mut opts.uncorrelated, 2),
        (b'i', _) => flag(&mut opts.irradiance, 2),
        (b'b', b'v') => flag(&mut opts.backface_visible, 3),
        (b'd', b't') => float(&mut opts.direct_threshold),
        (b'd', b'c') => float(&mut opts.direct_certainty),
        (b'd', b'j') => float(&mut opts.direct_jitter),
        (b'd', b's') => float(&mut opts.source_subdivision),
        (b'd', b'r') => int(&mut opts.direct_relays),
        (b'd', b'p') => int(&mut opts.virtual_pretest_density),
        (b'd', b'v') => flag(&mut opts.direct_visibility, 3),
        (b's', b't') => float(&mut opts.specular_threshold),
        (b's', b's') => float(&mut opts.specular_sampling),
        (b'l', b'r') => int(&mut opts.limit_reflection),
        (b'l', b'w') => float(&mut opts.limit_weight),
        (b'a', b'v') => color(&mut opts.ambient_value),
        (b'a', b'w') => int(&mut opts.ambient_value_weight),
        (b'a', b'a') => float(&mut opts.ambient_accuracy),
        (b'a', b'r') => int(&mut opts.ambient_resolution),
        (b'a', b'd') => int(&mut opts.ambient_divisions),
        (b'a', b's') => int(&mut opts.ambient_super_samples),
        (b'a', b'b') => int(&mut opts.ambient_bounces),
        (b'a', b'f') => {
            expect(words, at, 3, "s")?;
            opts.ambient_file = Some(words[at + 1].clone());
            Ok(Some(1))
        }
        (b'a', b'i' | b'I' | b'e' | b'E') => {
            modifier_list_option(words, at, "ambient", &mut opts.ambient_modifiers)?;
            Ok(Some(1))
        }
        (b'a', b'm') => {
            if float(&mut opts.photon_max_radius).is_err() || opts.photon_max_radius <= 0.0 {
                return Err(Error::user("invalid max photon search radius"));
            }
            Ok(Some(1))
        }
        (b'a', b'p') => photon_map_option(words, at, opts),
        (b'm', b'e') => color(&mut opts.mist_extinction),
        (b'm', b'a') => color(&mut opts.mist_albedo),
        (b'm', b'g') => float(&mut opts.mist_eccentricity),
        (b'm', b's') => float(&mut opts.mist_sampling_distance),
        _ => Ok(None),
    }
}

/// `-ap file [bwidth1 [bwidth2]]` (pmapopt.c): asking for a photon map
/// makes `-ab 0` (so far) 1; a missing bandwidth is warned and defaults to
/// 40; a zero bandwidth, or a second not above the first, is a command
/// line error; more than six maps are refused.
fn photon_map_option(words: &[String], at: usize, opts: &mut RenderOptions) -> Result<Option<usize>> {
    use crate::pmap::maps::{PmapParam, DEFAULT_GATHER};
    use super::args::{command_line_error, values_ok};
    expect(words, at, 3, "s")?;
    opts.ambient_bounces += (opts.ambient_bounces == 0) as i32;
    if opts.photon_maps.len() >= 6 {
        return Err(Error::user("too many photon maps"));
    }
    let file = words[at + 1].clone();
    if !values_ok(words, at, "si") {
        crate::error::warning(format!("missing photon lookup bandwidth, defaulting to {DEFAULT_GATHER}"));
        opts.photon_maps.push(PmapParam { file, min_gather: DEFAULT_GATHER, max_gather: DEFAULT_GATHER });
        return Ok(Some(1));
    }
    let min = atoi(&words[at + 2]);
    if min == 0 {
        return Err(command_line_error(&words[at]));
    }
    // A negative count wraps as Radiance's unsigned does: refuse it instead.
    let min = usize::try_from(min).map_err(|_| command_line_error(&words[at]))?;
    if !values_ok(words, at, "sii") {
        opts.photon_maps.push(PmapParam { file, min_gather: min, max_gather: min });
        return Ok(Some(2));
    }
    let max = atoi(&words[at + 3]);
    if max <= 0 || min >= max as usize {
        return Err(command_line_error(&words[at]));
    }
    opts.photon_maps.push(PmapParam { file, min_gather: min, max_gather: max as usize });
    Ok(Some(3))
}

/// `-?i name`, `-?e name`, `-?I file`, `-?E file` (third letter of the
/// word): add to an include or exclude list; `what` names the list in the
/// error for an unreadable file (`ambient`, `trace`).
pub fn modifier_list_option(words: &[String], at: usize, what: &str, list: &mut ModifierList) -> Result<()> {
    expect(words, at, 3, "s")?;
    let kind = words[at].as_bytes()[2];
    let include = kind.eq_ignore_ascii_case(&b'i');
    let names = if kind.is_ascii_uppercase() {
        let file = &words[at + 1];
        let which = if include { "include" } else { "exclude" };
        word_file(file).ok_or_else(|| {
            Error::system(format!(
                "cannot open {what} {which} file \"{file}\": No such file or directory"
            ))
        })?
    } else {
        vec![words[at + 1].clone()]
    };
    add_to_list(list, include, names);
    Ok(())
}

/// Add names to an include (`-ai`/`-ti`) or exclude list; switching from one
/// kind to the other discards the names given so far.
pub fn add_to_list(list: &mut ModifierList, include: bool, names: Vec<String>) {
    match (list, include) {
        (ModifierList::Include(v), true) | (ModifierList::Exclude(v), false) => v.extend(names),
        (list, true) => *list = ModifierList::Include(names),
        (list, false) => *list = ModifierList::Exclude(names),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::args::command_line_error;

    fn parse(list: &[&str]) -> Result<(RenderOptions, usize)> {
        let words: Vec<String> = list.iter().map(|s| s.to_string()).collect();
        let mut opts = RenderOptions::rtrace_defaults();
        let mut at = 0;
        while at < words.len() {
            match parse_render_option(&words, at, &mut opts)? {
                Some(n) => at += 1 + n,
                None => return Err(command_line_error(&words[at])),
            }
        }
        Ok((opts, at))
    }

    #[test]
    fn values_and_toggles() {
        let (o, _) = parse(&["-ab", "2", "-aa", ".05", "-av", "1", "2", "3", "-u", "-bv-", "-lr", "+4"]).unwrap();
        assert_eq!(o.ambient_bounces, 2);
        assert_eq!(o.ambient_accuracy, 0.05);
        assert_eq!(o.ambient_value, Color::new(1.0, 2.0, 3.0));
        assert!(!o.uncorrelated);
        assert!(!o.backface_visible);
        assert_eq!(o.limit_reflection, 4);
    }

    #[test]
    fn bad_words_are_command_line_errors() {
        for bad in [&["-ab2"][..], &["-abx", "2"], &["-ab", "1.5"], &["-av", "1", "2"], &["-dt", "inf"], &["-uy"]] {
            let err = parse(bad).unwrap_err();
            assert_eq!(err.message, format!("command line error at '{}'", bad[0]));
        }
    }

    #[test]
    fn modifier_lists_switch_kind() {
        let (o, _) = parse(&["-ae", "a", "-ae", "b"]).unwrap();
        assert_eq!(o.ambient_modifiers, ModifierList::Exclude(vec!["a".into(), "b".into()]));
        let (o, _) = parse(&["-ae", "a", "-ai", "c"]).unwrap();
        assert_eq!(o.ambient_modifiers, ModifierList::Include(vec!["c".into()]));
    }

    #[test]
    fn unknown_words_are_left_to_the_caller() {
        let words: Vec<String> = ["-x", "3"].iter().map(|s| s.to_string()).collect();
        let mut opts = RenderOptions::rtrace_defaults();
        assert_eq!(parse_render_option(&words, 0, &mut opts), Ok(None));
    }
}
