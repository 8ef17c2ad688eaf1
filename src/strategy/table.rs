// The table of built-in strategies: one row per rule a `.hgs` file may name (MODEL M8,
// LANGUAGE L2.2). Not a module: this file is one `strategy_table!` invocation, `include!`d
// twice, and each place defines the macro to keep its own columns (an "X-macro"):
//
// - `crate::model::settings` keeps name, teams, why_not, doc and settings: what checking,
//   `--set`, `check --explain`, the help text, the error messages and `docs/settings.md` read.
//   Its macro drops `build` and `protocol` unexpanded, so the model's compiled code names no
//   rule and the model still imports nothing above it.
// - `crate::strategy::registry` keeps name, build and protocol: the constructors of one
//   agent's rule and of the team protocol, which it resolves against `crate::strategy`.
//
// Adding a built-in rule: its own file in src/strategy/ (with its `mod` line) and one row
// here. A setting of it is a `Setting` in its row's `settings` (block `Strategy(its name)`);
// `spec` makes a team's `StrategySpec` with the rule's defaults; a rule without a variant of
// its own (`spec: None`) keeps its values in `StrategySpec::Named` and reads them with
// `StrategySpec::value`. A setting both teams of a
// rule must hold the same is `shared: true`; a rule that all its teams must use together
// (one side alone cannot run it) says so in `together`.
strategy_table! {
    {
        name: "eg",
        teams: ALL_TEAMS,
        why_not: "",
        doc: "The paper's expected-gain rule (docs/model.md, “Margins, counters and expected gain”).",
        settings: &[],
        spec: Some(|_| StrategySpec::Eg),
        together: None,
        build: |_, _, _| Box::new(ExpectedGain),
        protocol: None,
    },
    {
        name: "nearest",
        teams: ALL_TEAMS,
        why_not: "",
        doc: "The nearest selectable job (docs/model.md, “Strategies”).",
        settings: &[],
        spec: Some(|_| StrategySpec::Nearest),
        together: None,
        build: |_, _, _| Box::new(Nearest),
        protocol: None,
    },
    {
        name: "random-walk",
        teams: &[Role::Hunters],
        why_not: "a random walk explores; it is a hunters' strategy (docs/model.md, “Strategies”)",
        doc: "Truncated power-law random walk of hunters (docs/model.md, “Strategies”).",
        settings: &[
            Setting {
                name: "flight",
                aliases: &[],
                block: Block::Strategy("random-walk"),
                teams: &[Role::Hunters],
                in_block: true,
                kind: Kind::Number { min: 1.0, max: MAX_RADIUS, unit: "cells" },
                default: "the map's larger side / 4",
                target: Target::StrategySetting,
                doc: "L_max, the longest flight of the truncated power law (docs/model.md, “Strategies”).",
                check: Check { example: "the longest flight L_max in cells, e.g. `25`", rules: &[Rule::AtLeast("L_max is the longest flight of the truncated power law, at least 1 cell (docs/model.md, “Strategies”)")] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::RandomWalk { flight } => flight.map(Value::Number), _ => None },
                    set: |st, v| if let StrategySpec::RandomWalk { flight } = st { *flight = Some(v.number()) },
                },
                absent: Absent::Computed(|s| format!("flight {}: by default the map's larger side / 4 (docs/model.md, “Strategies”)", format_number(s.grid.width().max(s.grid.height()) as f64 / 4.0))),
                shared: false,
            },
        ],
        spec: Some(|_| StrategySpec::RandomWalk { flight: None }),
        together: None,
        build: |spec, _, ctx| Box::new(RandomWalk::for_spec(spec, ctx)),
        protocol: None,
    },
    {
        name: "partition",
        teams: &[Role::Hunters],
        why_not: "scene partitioning splits frontiers among hunters (docs/model.md, “Strategies”)",
        doc: "Voronoi scene partitioning of frontiers among hunters (docs/model.md, “Strategies”).",
        settings: &[],
        spec: Some(|_| StrategySpec::Partition),
        together: None,
        build: |_, _, _| Box::new(Partition),
        protocol: None,
    },
    {
        name: "negotiation",
        teams: SPECIALISTS,
        why_not: "generalists decide by the expected-gain rule or by nearest job (docs/model.md, “Strategies”)",
        doc: "The negotiation benchmark: hunters sell detected tasks to gatherers (docs/model.md, “Strategies”).",
        settings: &[
            Setting {
                name: "incomes",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: true,
                kind: Kind::Numbers { count: 3, max: MAX_AMOUNT },
                default: "140 140 140",
                target: Target::StrategySetting,
                doc: "I_h I_g I_ex, the incomes of hunting, gathering and exploring; shared by both teams (docs/model.md, “Strategies”, M8.6).",
                check: Check { example: "three incomes `I_h I_g I_ex`, e.g. `140 140 140`", rules: &[Rule::NotNegative("incomes are amounts ≥ 0 (docs/model.md, “Strategies”)")] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::numbers_of(&n.incomes)), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { let i = v.numbers(); n.incomes = [i[0], i[1], i[2]]; },
                },
                absent: Absent::Omitted,
                shared: true,
            },
            Setting {
                name: "margins",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: true,
                kind: Kind::Fractions(2),
                default: "hunters 0.1 0.1, gatherers 0.45 0.45",
                target: Target::StrategySetting,
                doc: "α β, this team's bargaining margins (docs/model.md, “Strategies”).",
                check: Check { example: "two fractions `α β`, e.g. `0.1 0.1`", rules: &[] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::numbers_of(&[n.margins.0, n.margins.1])), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { let m = v.numbers(); n.margins = (m[0], m[1]); },
                },
                absent: Absent::Omitted,
                shared: false,
            },
            Setting {
                name: "margins.alpha",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: false,
                kind: Kind::Fractions(1),
                default: "hunters 0.1, gatherers 0.45",
                target: Target::StrategySetting,
                doc: "α alone, for sweeps such as the platform's α_h ∈ [0, 0.15] (docs/model.md, “Strategies”).",
                check: Check { example: "a fraction α, e.g. `0.1`", rules: &[] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::Number(n.margins.0)), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { n.margins.0 = v.number(); },
                },
                absent: Absent::Omitted,
                shared: false,
            },
            Setting {
                name: "margins.beta",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: false,
                kind: Kind::Fractions(1),
                default: "hunters 0.1, gatherers 0.45",
                target: Target::StrategySetting,
                doc: "β alone, for sweeps such as the platform's β_h ∈ [0, 0.15] (docs/model.md, “Strategies”).",
                check: Check { example: "a fraction β, e.g. `0.1`", rules: &[] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::Number(n.margins.1)), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { n.margins.1 = v.number(); },
                },
                absent: Absent::Omitted,
                shared: false,
            },
            Setting {
                name: "wait",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: true,
                kind: Kind::Number { min: 0.0, max: MAX_HORIZON, unit: "time units" },
                default: "50",
                target: Target::StrategySetting,
                doc: "t_h, how long a hunter waits for a gatherer to trade with; shared by both teams (docs/model.md, “Strategies”, M8.6).",
                check: Check { example: "a waiting limit in time units, e.g. `50`", rules: &[Rule::NotNegative("the waiting limit t_h is a number of time units ≥ 0")] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::Number(n.wait)), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { n.wait = v.number(); },
                },
                absent: Absent::Omitted,
                shared: true,
            },
            Setting {
                name: "queue",
                aliases: &[],
                block: Block::Strategy("negotiation"),
                teams: SPECIALISTS,
                in_block: true,
                kind: Kind::Whole { min: 1, max: MAX_QUEUE as u64 },
                default: "1",
                target: Target::StrategySetting,
                doc: "q_g, how many bought tasks a gatherer may queue; shared by both teams (docs/model.md, “Strategies”, M8.6).",
                check: Check { example: "a queue capacity q_g ≥ 1, e.g. `1`", rules: &[] },
                field: Field::Strategy {
                    get: |st| match st { StrategySpec::Negotiation(n) => Some(Value::Number(n.queue as f64)), _ => None },
                    set: |st, v| if let StrategySpec::Negotiation(n) = st { n.queue = v.number() as u32; },
                },
                absent: Absent::Omitted,
                shared: true,
            },
        ],
        spec: Some(|role| {
            StrategySpec::Negotiation(NegotiationSpec {
                incomes: [defaults::NEGOTIATION_INCOME; 3],
                // Each team's own margins (MODEL M8.4).
                margins: match role {
                    Role::Gatherers => defaults::NEGOTIATION_GATHERER_MARGINS,
                    _ => defaults::NEGOTIATION_HUNTER_MARGINS,
                },
                wait: defaults::NEGOTIATION_WAIT,
                queue: defaults::NEGOTIATION_QUEUE,
            })
        }),
        together: Some(Together {
            code: "hgs::negotiation",
            verb: "negotiate",
            label: "negotiation on one team only",
            why: "the negotiation benchmark needs both teams (docs/model.md, “Strategies”, M8.6)",
        }),
        // Negotiating hunters explore by nearest frontier, negotiating gatherers walk their
        // queues; the trading between them is the team protocol (MODEL M8.4).
        build: |_, role, _| match role {
            Role::Gatherers => Box::new(QueueNearest),
            _ => Box::new(Nearest),
        },
        protocol: Some(negotiation::protocol),
    },
}
