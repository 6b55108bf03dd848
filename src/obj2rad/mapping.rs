//! obj2rad's material mapping files (`-m`, Radiance's trans.c):
//! `material (Qualifier "name") (Qualifier [min:max]) (Qualifier n) ;`
//! rules, read with the scanf patterns Radiance uses; the last rule a face
//! satisfies gives its material.

/// obj2rad's qualifiers, in their order.
pub const QUALIFIERS: [&str; 5] = ["Material", "Map", "Group", "Object", "Face"];
pub const Q_MTL: usize = 0;
pub const Q_MAP: usize = 1;
pub const Q_GRP: usize = 2;
pub const Q_OBJ: usize = 3;
pub const Q_FAC: usize = 4;

/// One condition: a name, or an inclusive integer range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum IdMatch {
    Name(Vec<u8>),
    Range(i32, i32),
}

impl IdMatch {
    pub fn matches_name(&self, name: &[u8]) -> bool {
        matches!(self, IdMatch::Name(n) if n == name)
    }

    pub fn matches_number(&self, k: i32) -> bool {
        matches!(*self, IdMatch::Range(lo, hi) if lo <= k && k <= hi)
    }
}

/// A rule: its material and a condition per qualifier (or none).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rule {
    pub material: Vec<u8>,
    pub conds: [Option<IdMatch>; 5],
}

/// A scanf-like cursor over the mapping file's bytes.
struct Scan<'a> {
    b: &'a [u8],
    p: usize,
}

fn c_space(c: u8) -> bool {
    crate::scene::words::is_space(c)
}

impl Scan<'_> {
    fn getc(&mut self) -> Option<u8> {
        let c = self.b.get(self.p).copied();
        if c.is_some() {
            self.p += 1;
        }
        c
    }

    fn skip_space(&mut self) {
        while self.b.get(self.p).is_some_and(|&c| c_space(c)) {
            self.p += 1;
        }
    }

    /// `%[^set]`: one or more bytes not in `stop`.
    fn run_until(&mut self, stop: impl Fn(u8) -> bool) -> Option<Vec<u8>> {
        let start = self.p;
        while self.b.get(self.p).is_some_and(|&c| !stop(c)) {
            self.p += 1;
        }
        (self.p > start).then(|| self.b[start..self.p].to_vec())
    }

    /// A literal in a scanf format: matched if present (a mismatch leaves
    /// the byte unread).
    fn literal(&mut self, c: u8) -> bool {
        if self.b.get(self.p) == Some(&c) {
            self.p += 1;
            true
        } else {
            false
        }
    }

    /// `%d`: blanks, a sign, digits.
    fn int(&mut self) -> Option<i32> {
        self.skip_space();
        let start = self.p;
        if matches!(self.b.get(self.p), Some(b'-' | b'+')) {
            self.p += 1;
        }
        let digits = self.p;
        while self.b.get(self.p).is_some_and(u8::is_ascii_digit) {
            self.p += 1;
        }
        if self.p == digits {
            return None;
        }
        Some(crate::wavefront::c_atoi(&self.b[start..self.p]))
    }

    /// Format text " ) ": blanks, then `)` if there.
    fn close(&mut self) {
        self.skip_space();
        self.literal(b')');
    }
}

/// Read the rules of a mapping file's text (`file` names it in messages,
/// which are the whole line Radiance prints).
pub fn parse(text: &[u8], file: &str) -> Result<Vec<Rule>, String> {
    let mut s = Scan { b: text, p: 0 };
    let mut rules = Vec::new();
    loop {
        s.skip_space();
        let Some(word) = s.run_until(|c| matches!(c, b' ' | b'\t' | b';' | b'\n')) else { break };
        if word[0] == b'#' {
            while let Some(c) = s.getc() {
                if c == b'\n' {
                    break;
                }
            }
            continue;
        }
        let n = rules.len() + 1;
        let err = |what: &str| format!("{file}: {what} for rule {n}");
        let mut rule = Rule { material: word, conds: Default::default() };
        'conds: loop {
            loop {
                match s.getc() {
                    Some(b'(') => break,
                    Some(b';') | None => break 'conds,
                    _ => {}
                }
            }
            s.skip_space();
            let Some(name) = s.run_until(c_space) else { return Err(err("missing variable")) };
            s.skip_space();
            let Some(q) = QUALIFIERS.iter().position(|&q| q.as_bytes() == name) else {
                return Err(err("unknown variable"));
            };
            if rule.conds[q].is_some() {
                return Err(err("variable repeated"));
            }
            let cond = match s.getc() {
                Some(b'"') => {
                    let Some(v) = s.run_until(|c| c == b'"') else { return Err(err("bad string value")) };
                    if s.literal(b'"') {
                        s.close();
                    }
                    IdMatch::Name(v)
                }
                Some(b'[') => {
                    let Some(lo) = s.int() else { return Err(err("bad range value")) };
                    s.skip_space();
                    let hi = if s.literal(b':') { s.int() } else { None };
                    let Some(hi) = hi else { return Err(err("bad range value")) };
                    s.skip_space();
                    if s.literal(b']') {
                        s.close();
                    }
                    if lo > hi {
                        return Err(err("reverse range value"));
                    }
                    IdMatch::Range(lo, hi)
                }
                Some(c) if c.is_ascii_digit() || c == b'-' => {
                    s.p -= 1;
                    let Some(k) = s.int() else { return Err(err("bad number id")) };
                    s.close();
                    IdMatch::Range(k, k)
                }
                _ => return Err(err("unrecognizable value")),
            };
            rule.conds[q] = Some(cond);
        }
        rules.push(rule);
    }
    Ok(rules)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_as_the_man_page_writes_them() {
        let text = b"# comment line\ndefault ;\nwood (Group \"thingy\") (Map \"pine\") ;\nwood (Face [50:175]) (Group \"yohey\") ;\nx (Face 3);";
        let r = parse(text, "m").unwrap();
        assert_eq!(r.len(), 4);
        assert_eq!(r[0].material, b"default");
        assert!(r[0].conds.iter().all(Option::is_none));
        assert_eq!(r[1].conds[Q_GRP], Some(IdMatch::Name(b"thingy".to_vec())));
        assert_eq!(r[1].conds[Q_MAP], Some(IdMatch::Name(b"pine".to_vec())));
        assert_eq!(r[2].conds[Q_FAC], Some(IdMatch::Range(50, 175)));
        assert_eq!(r[3].conds[Q_FAC], Some(IdMatch::Range(3, 3)));
    }

    #[test]
    fn errors_name_the_rule() {
        assert_eq!(parse(b"a (Colour \"x\") ;", "m").unwrap_err(), "m: unknown variable for rule 1");
        assert_eq!(parse(b"a ;\nb (Face [5:2]) ;", "m").unwrap_err(), "m: reverse range value for rule 2");
        assert_eq!(parse(b"a (Face x) ;", "m").unwrap_err(), "m: unrecognizable value for rule 1");
        assert_eq!(parse(b"a (Group \"x\") (Group \"y\");", "m").unwrap_err(), "m: variable repeated for rule 1");
    }
}
