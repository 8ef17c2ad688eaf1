//! Syntax error recovery and its wording: for each statement the tolerant grammar could not
//! read, the strict re-parse's furthest failure in the user's words ("expected a number, a
//! point or `}`"), the messages for mistakes that "expected …" explains badly (an unclosed
//! string or inline map, a statement in the wrong block, units after a number, a decimal
//! comma, a block whose `}` is missing before the next block), and the closing count.

use super::*;

/// The user's words for a grammar rule in an "expected …" list; `None` hides the rule.
pub(super) fn rule_words(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::EOI => "the end of the file",
        Rule::item => "a `scenario` or `experiment` block",
        Rule::scenario_stmt
        | Rule::settings_stmt
        | Rule::team_stmt
        | Rule::setting
        | Rule::setting_name => "a setting",
        Rule::map_stmt => "a map statement",
        Rule::experiment_stmt => "an experiment statement",
        Rule::assignment => "an assignment `PATH = VALUE`",
        Rule::value | Rule::list_item | Rule::assigned => "a value",
        Rule::number => "a number",
        Rule::percent => "a percentage",
        Rule::string => "a string",
        Rule::triple => "`\"\"\"`",
        Rule::point => "a point `(x, y)`",
        Rule::range => "a range `a .. b`",
        Rule::list => "a list `[…]`",
        Rule::word_value | Rule::word => "a name",
        Rule::strategy_name => "a strategy name",
        Rule::path => "a parameter path",
        Rule::block_name => "a name in quotes",
        Rule::comparison => "`>`, `<` or `!=`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::rparen => "`)`",
        Rule::rbracket => "`]`",
        Rule::comma => "`,`",
        Rule::dotdot => "`..`",
        Rule::equals => "`=`",
        Rule::times => "`x`",
        Rule::kw_to => "`to`",
        Rule::kw_width => "`width`",
        Rule::door | Rule::kw_door => "`door`",
        Rule::kw_blocks => "`blocks`",
        Rule::kw_size => "`size`",
        Rule::kw_over => "`over`",
        Rule::kw_step => "`step`",
        Rule::kw_paired => "`paired`",
        Rule::kw_by => "`by`",
        Rule::kw_on => "`on`",
        Rule::kw_scenario => "`scenario`",
        Rule::kw_experiment => "`experiment`",
        Rule::kw_extends => "`extends`",
        _ => return None,
    })
}

/// Where a rule goes in an "expected …" list: tokens that continue the current statement
/// first, then the statements that could start here, then what ends the block or file.
pub(super) fn rule_rank(rule: Rule) -> u8 {
    match rule {
        Rule::item
        | Rule::scenario_stmt
        | Rule::settings_stmt
        | Rule::team_stmt
        | Rule::setting
        | Rule::setting_name
        | Rule::map_stmt
        | Rule::experiment_stmt
        | Rule::assignment => 1,
        Rule::rbrace | Rule::EOI => 2,
        _ => 0,
    }
}

/// "name the strategy: `strategy eg`, `nearest`, … or `negotiation`", over every strategy a
/// file may name. Built again (and kept) only when a registration has lengthened the list.
fn strategy_help() -> &'static str {
    static HELP: std::sync::Mutex<Option<(usize, &'static str)>> = std::sync::Mutex::new(None);
    let names = crate::model::settings::strategies();
    let mut help = HELP.lock().unwrap_or_else(|e| e.into_inner());
    match *help {
        Some((n, text)) if n == names.len() => text,
        _ => {
            let words: Vec<String> = names
                .iter()
                .enumerate()
                .map(|(i, s)| match i {
                    0 => format!("strategy {}", s.name),
                    _ => s.name.to_string(),
                })
                .collect();
            let list = crate::model::set::join_quoted(words.iter().map(String::as_str), "or");
            let text: &'static str =
                Box::leak(format!("name the strategy: {list}").into_boxed_str());
            *help = Some((names.len(), text));
            text
        }
    }
}

/// How to fix a syntax error, from the most specific token that was expected.
pub(super) fn token_help(rules: &[Rule]) -> Option<&'static str> {
    let has = |r: Rule| rules.contains(&r);
    if has(Rule::comma) && !has(Rule::rbracket) || has(Rule::rparen) {
        return Some(POINT_HELP);
    }
    if has(Rule::rbracket) {
        return Some("a list is written `[a, b, c]`");
    }
    if has(Rule::dotdot) {
        return Some("a range is written `a .. b`, e.g. `10 .. 110`");
    }
    if has(Rule::kw_to) {
        return Some("lines and rectangles are written `A to B`, e.g. `block (1, 1) to (5, 3)`");
    }
    if has(Rule::times) {
        return Some("the map size is written `size W x H`, e.g. `size 100 x 100`");
    }
    if has(Rule::kw_blocks) || has(Rule::kw_size) {
        return Some("write `scatter N blocks size a .. b`, e.g. `scatter 40 blocks size 2 .. 5`");
    }
    if has(Rule::kw_over) || has(Rule::kw_step) {
        return Some(
            "write `vary PATH over [v, …]` or `vary PATH over a .. b step s`, e.g. `vary gatherers.coordination over 0 .. 1 step 0.2`",
        );
    }
    if has(Rule::kw_paired) || has(Rule::comparison) {
        return Some("write `test paired \"a\" > \"b\" [by 15%]` (or `<`, `!=`)");
    }
    if has(Rule::equals) {
        return Some("a variant assigns values: `PATH = VALUE`, e.g. `hunters.strategy = nearest`");
    }
    if has(Rule::strategy_name) {
        return Some(strategy_help());
    }
    if has(Rule::triple) {
        return Some("an inline map is written `ascii \"\"\"` then its rows, then `\"\"\"`");
    }
    if has(Rule::lbrace) {
        return Some("a block's statements go between `{` and `}`, e.g. `scenario \"s\" { … }`");
    }
    if has(Rule::block_name) {
        return Some("give the name as a string, e.g. `scenario \"confined\" {`");
    }
    None
}

pub(super) const POINT_HELP: &str =
    "a point is written `(x, y)` with whole numbers, e.g. `(10, 20)`";

/// Whether `pos` is inside an unclosed `(` on its line (the error is in a point).
pub(super) fn inside_point(text: &str, pos: usize) -> bool {
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..pos];
    before
        .rfind('(')
        .is_some_and(|open| !before[open..].contains(')'))
}

/// "numbers take no units", for the unit `unit` written after a value of `setting`; the help
/// says what the setting is measured in, from the settings registry.
pub(crate) fn units_diagnostic(setting: &str, unit: &str, at: Location) -> Diagnostic {
    let measured = crate::model::settings::all()
        .find(|s| s.is_called(setting))
        .and_then(|s| match s.kind {
            crate::model::settings::Kind::Number { unit, .. }
            | crate::model::settings::Kind::NumberOrOff { unit, .. }
                if !unit.is_empty() =>
            {
                Some(unit)
            }
            crate::model::settings::Kind::TimeOrOff => Some("time units"),
            _ => None,
        });
    let help = match measured {
        Some(u) => format!("write the number alone: `{setting}` is in {u}"),
        None => "write the number alone".to_string(),
    };
    Diagnostic::error(
        "hgs::syntax",
        format!("numbers take no units (found `{unit}`)"),
    )
    .at(at, "a unit")
    .with_help(help)
}

/// Joins "a, b or c".
pub(super) fn join_or(words: &[String]) -> String {
    match words {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The token at `pos` in the user's words, and its span.
pub(super) fn found_token(text: &str, pos: usize) -> (String, Span) {
    let rest = &text[pos..];
    let Some(c) = rest.chars().next() else {
        return ("the end of the file".into(), Span::new(pos, pos));
    };
    if c == '\n' || c == '\r' {
        return ("the end of the line".into(), Span::new(pos, pos));
    }
    if is_word_char(c) {
        let len = rest
            .find(|ch: char| !is_word_char(ch))
            .unwrap_or(rest.len());
        let shown: String = rest[..len].chars().take(30).collect();
        let dots = if rest[..len].chars().count() > 30 {
            "…"
        } else {
            ""
        };
        return (format!("`{shown}{dots}`"), Span::new(pos, pos + len));
    }
    for op in ["..", "!="] {
        if rest.starts_with(op) {
            return (format!("`{op}`"), Span::new(pos, pos + 2));
        }
    }
    let span = Span::new(pos, pos + c.len_utf8());
    let words = if c.is_control() || c == '\u{FFFD}' {
        format!("the character U+{:04X}", c as u32)
    } else {
        format!("`{c}`")
    };
    (words, span)
}

/// The blocks that sit side by side in a scenario.
pub(super) const SCENARIO_BLOCKS: [&str; 6] = [
    "map",
    "tasks",
    "knowledge",
    "hunters",
    "gatherers",
    "generalists",
];

impl Builder<'_> {
    pub(super) fn finish(&mut self) {
        if !self.junk_ran_to_end && !self.string_swallowed_brace.get() {
            for (what, open) in std::mem::take(&mut self.unclosed) {
                self.syntax_error(
                    Diagnostic::error("hgs::syntax", format!("the {what} block is never closed"))
                        .at(self.loc(open), "this `{` has no matching `}`")
                        .with_help("add `}` where the block ends"),
                );
            }
        }
        if self.syntax_errors > MAX_SYNTAX_DIAGNOSTICS {
            let more = self.syntax_errors - MAX_SYNTAX_DIAGNOSTICS;
            self.diags.push(
                Diagnostic::error(
                    "hgs::syntax",
                    format!("{more} more syntax errors are not shown"),
                )
                .with_help("fix the errors above first; is this really a `.hgs` file?"),
            );
        }
    }

    /// A block of the scenario found inside another block while some block is never closed:
    /// the block it is in lacks its `}`, which then closes the scenario too early (or never).
    /// That cause leads, as one diagnostic in place of the "never closed" ones, and the
    /// misplaced blocks it explains are returned for lowering to pass over in silence.
    pub(super) fn missing_close_before_block(
        &mut self,
        file: &File,
    ) -> std::collections::HashSet<usize> {
        let mut explained = std::collections::HashSet::new();
        if self.unclosed.is_empty() || self.junk_ran_to_end || self.string_swallowed_brace.get() {
            return explained;
        }
        let Some(scenario) = file.items.iter().find_map(|i| match i {
            TopItem::Scenario(b) => Some(b),
            _ => None,
        }) else {
            return explained;
        };
        let mut first: Option<(&Frame, &Misplaced)> = None;
        for st in &scenario.stmts {
            let (frame, misplaced): (&Frame, Vec<&Misplaced>) = match st {
                ScenarioStmt::Map(m) => (
                    &m.frame,
                    m.stmts
                        .iter()
                        .filter_map(|s| match s {
                            MapStmt::Misplaced(mp) => Some(mp),
                            _ => None,
                        })
                        .collect(),
                ),
                ScenarioStmt::Settings(sb) => (
                    &sb.frame,
                    sb.stmts
                        .iter()
                        .filter_map(|s| match s {
                            SettingsStmt::Misplaced(mp) => Some(mp),
                            _ => None,
                        })
                        .collect(),
                ),
                ScenarioStmt::Team(t) => (
                    &t.frame,
                    t.stmts
                        .iter()
                        .filter_map(|s| match s {
                            TeamStmt::Misplaced(mp) => Some(mp),
                            _ => None,
                        })
                        .collect(),
                ),
                _ => continue,
            };
            for mp in misplaced {
                if SCENARIO_BLOCKS.contains(&mp.name.node.as_str()) {
                    first.get_or_insert((frame, mp));
                    explained.insert(mp.name.span.start);
                }
            }
        }
        let Some((frame, mp)) = first else {
            return explained;
        };
        self.unclosed.clear();
        let outer = &frame.keyword.node;
        let inner = &mp.name.node;
        self.syntax_error(
            Diagnostic::error(
                "hgs::syntax",
                format!("the `{outer}` block is not closed before `{inner}`"),
            )
            .at(
                self.loc(frame.open),
                format!("this `{{` of `{outer}` has no `}}` before `{inner}`"),
            )
            .with_related(
                self.loc(mp.name.span),
                format!("`{inner}` starts here, inside `{outer}`"),
            )
            .with_help(format!(
                "is a `}}` missing before `{inner}`? Blocks of the scenario sit side by side, so \
                 the `}}` that closes `{outer}` later closes the scenario instead"
            )),
        );
        explained
    }

    pub(super) fn syntax_error(&mut self, d: Diagnostic) {
        self.syntax_errors += 1;
        if self.syntax_errors <= MAX_SYNTAX_DIAGNOSTICS {
            self.diags.push(d);
        }
    }

    // ------------------------------------------------------------ recovery

    /// The syntax diagnostic of one statement that did not parse.
    pub(super) fn junk_diagnostic(
        &mut self,
        ctx: Context,
        from: usize,
        junk: Span,
        prev: Option<PrevSetting>,
    ) {
        let text = self.text;
        if junk.end >= text.trim_end().len() {
            self.junk_ran_to_end = true;
        }
        if self.syntax_errors >= MAX_SYNTAX_DIAGNOSTICS {
            self.syntax_errors += 1;
            return;
        }
        let (pos, positives) = match HgsParser::parse(ctx.strict_rule(), &text[from..]) {
            Err(e) => {
                let p = match e.location {
                    InputLocation::Pos(p) => p,
                    InputLocation::Span((s, _)) => s,
                };
                let positives = match e.variant {
                    pest::error::ErrorVariant::ParsingError { positives, .. } => positives,
                    _ => Vec::new(),
                };
                (from + p, positives)
            }
            Ok(_) => (junk.start, Vec::new()),
        };
        let pos = pos.clamp(junk.start, junk.end);
        if let Some(d) = prev.as_ref().and_then(|p| self.number_syntax_error(p, pos)) {
            self.syntax_error(d);
            return;
        }
        if let Some(d) = self.special_syntax_error(ctx, pos, junk) {
            self.syntax_error(d);
            return;
        }

        // (priority, words): what continues the current construct first, then new
        // statements, then the end of the block or file.
        let mut ranked: Vec<(u8, String)> = Vec::new();
        let mut push = |rank: u8, w: String| {
            if !ranked.iter().any(|(_, x)| *x == w) {
                ranked.push((rank, w));
            }
        };
        // The setting just before the error, when the error is where its values would go on.
        let shape = prev
            .as_ref()
            .filter(|_| pos == junk.start)
            .map(|p| (p, crate::lang::lower::setting_shape(ctx.block(), &p.name)));
        let mut kept: Vec<Rule> = Vec::new();
        for rule in &positives {
            let rank = rule_rank(*rule);
            match (rule, &shape) {
                // Say what the setting still takes, if anything.
                (Rule::value, Some((prev, Some((max, kind))))) => {
                    if prev.values < *max {
                        push(rank, kind.to_string());
                    }
                    continue;
                }
                // `seed 2021 $`: `..` would continue a range, but seed takes none.
                (Rule::dotdot, Some((_, Some((_, kind))))) if !kind.contains("range") => continue,
                _ => {}
            }
            kept.push(*rule);
            if let Some(w) = rule_words(*rule) {
                push(rank, w.to_string());
            }
            if *rule == Rule::scenario_stmt {
                push(rank, "a block".to_string());
            }
        }
        ranked.sort_by_key(|(rank, _)| *rank);
        let mut words: Vec<String> = ranked.into_iter().map(|(_, w)| w).collect();
        if words.is_empty() {
            words.push(match ctx {
                Context::File => "a `scenario` or `experiment` block".into(),
                _ => "a statement or `}`".into(),
            });
        }
        let expected = join_or(&words);
        let (found, span) = found_token(text, pos);
        let label = if pos >= text.len() {
            "the file ends here".to_string()
        } else {
            format!("expected {expected}")
        };
        let help = token_help(&kept)
            .or_else(|| inside_point(text, pos).then_some(POINT_HELP))
            .unwrap_or(ctx.help());
        self.syntax_error(
            Diagnostic::error("hgs::syntax", format!("expected {expected}, found {found}"))
                .at(self.loc(span), label)
                .with_help(help),
        );
    }

    /// Messages for the syntax errors that "expected …" explains badly.
    pub(super) fn special_syntax_error(
        &self,
        ctx: Context,
        pos: usize,
        junk: Span,
    ) -> Option<Diagnostic> {
        let text = self.text;
        let rest = &text[pos..];
        if rest.starts_with("\"\"\"") && !rest[3..].contains("\"\"\"") {
            return Some(
                Diagnostic::error("hgs::syntax", "this inline map's `\"\"\"` is never closed")
                    .at(self.loc(Span::new(pos, pos + 3)), "opened here")
                    .with_help("end the map's rows with `\"\"\"`"),
            );
        }
        if rest.starts_with('"') {
            if let Some(d) = self.string_error(pos) {
                return Some(d);
            }
        }
        if pos == junk.start {
            let word: String = rest.chars().take_while(|c| is_word_char(*c)).collect();
            let home = match word.as_str() {
                "size" | "wall" | "block" | "room" | "free" | "scatter" | "file" | "ascii"
                    if ctx != Context::Map =>
                {
                    Some(("a map statement", "inside `map { … }`"))
                }
                "vary" | "variant" | "test" | "plot" if ctx != Context::Experiment => {
                    Some(("an experiment statement", "inside `experiment { … }`"))
                }
                "strategy" if ctx != Context::Team => Some((
                    "a team setting",
                    "inside `hunters { … }`, `gatherers { … }` or `generalists { … }`",
                )),
                _ => None,
            };
            if let Some((what, place)) = home {
                if !(word == "size" && ctx == Context::Map) {
                    return Some(
                        Diagnostic::error(
                            "hgs::syntax",
                            format!("`{word}` is {what} and cannot be written here"),
                        )
                        .at(
                            self.loc(Span::new(pos, pos + word.len())),
                            "not allowed in this block",
                        )
                        .with_help(format!("move it {place}")),
                    );
                }
            }
        }
        None
    }

    /// A number written the way people write numbers, not the way `.hgs` does, where a
    /// setting's values stop: a unit after it (`speed 1 m/s`) or a decimal comma
    /// (`weight 0,2`). The error is at `pos`, just after the setting `prev`'s values.
    pub(super) fn number_syntax_error(&self, prev: &PrevSetting, pos: usize) -> Option<Diagnostic> {
        let text = self.text;
        let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
        let before = &text[line_start..pos];
        let rest = &text[pos..];
        let value_end = |from: usize| {
            from + text[from..]
                .find(|c: char| c.is_whitespace() || c == '}')
                .unwrap_or(text.len() - from)
        };
        // `0,2`: digits on both sides of the comma, outside a point.
        if before.ends_with(|c: char| c.is_ascii_digit())
            && rest.starts_with(',')
            && rest[1..].starts_with(|c: char| c.is_ascii_digit())
            && !inside_point(text, pos)
        {
            let digits = before.len() - before.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            let start = pos - digits;
            let end = value_end(pos);
            let written = &text[start..end];
            return Some(
                Diagnostic::error(
                    "hgs::syntax",
                    format!(
                        "`{written}` is not a number: `.hgs` numbers use `.` as the decimal point"
                    ),
                )
                .at(self.loc(Span::new(start, end)), "a decimal comma")
                .with_help(format!(
                    "use `.` as the decimal point: `{} {}`",
                    prev.name,
                    written.replace(',', ".")
                )),
            );
        }
        // `1 m/s`, `1m/s`, `5 km`: letters (read as a word value) then a `/`, after a number.
        let letters = before.len() - before.trim_end_matches(|c: char| c.is_alphabetic()).len();
        let head = &before[..before.len() - letters];
        if letters > 0
            && head.trim_end().ends_with(|c: char| c.is_ascii_digit())
            && rest.starts_with('/')
        {
            let start = pos - letters;
            Some(units_diagnostic(
                &prev.name,
                &text[start..value_end(pos)],
                self.loc(Span::new(start, value_end(pos))),
            ))
        } else {
            None
        }
    }

    /// An unterminated string or a bad escape in the string starting at `pos`.
    pub(super) fn string_error(&self, pos: usize) -> Option<Diagnostic> {
        let text = self.text;
        let mut chars = text[pos + 1..].char_indices();
        while let Some((i, c)) = chars.next() {
            let at = pos + 1 + i;
            match c {
                '"' => return None,
                '\n' => break,
                '\\' => match chars.next() {
                    Some((_, '"' | '\\')) => {}
                    Some((_, e)) if e != '\n' => {
                        return Some(
                            Diagnostic::error("hgs::syntax", format!("unknown escape `\\{e}` in a string"))
                                .at(self.loc(Span::new(at, at + 1 + e.len_utf8())), "not an escape")
                                .with_help(
                                    "strings know only `\\\"` (a quote) and `\\\\` (a backslash); in paths use `/`",
                                ),
                        );
                    }
                    _ => break,
                },
                _ => {}
            }
        }
        let line_end = text[pos..].find('\n').map_or(text.len(), |i| pos + i);
        if text[pos..line_end].contains('}') {
            self.string_swallowed_brace.set(true);
        }
        Some(
            Diagnostic::error("hgs::syntax", "this string is never closed")
                .at(self.loc(Span::new(pos, pos + 1)), "the string starts here")
                .with_help("end it with `\"` on the same line (a string cannot span lines)"),
        )
    }

    // ------------------------------------------------------------ tree
}
