//! A general fuzzy inference engine (Mamdani and Larsen style): linguistic variables,
//! rules as data or text, t-norms and s-norms, implication, aggregation and
//! defuzzification. The chapter's controller is [`Engine::fuzzy_pd`].
//!
//! Evaluation allocates nothing once the engine is built (the scratch space is
//! sized when rules are added).

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::error::{Error, Result, finite, positive};
use crate::fuzzy::membership::MembershipFunction;
use crate::fuzzy::operators::{Implication, SNorm, TNorm};

/// A linguistic term: a name and its membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The term's name, e.g. `ep` ("positive error").
    pub name: String,
    /// Its membership function.
    pub mf: MembershipFunction,
}

impl Term {
    /// A term.
    pub fn new(name: &str, mf: MembershipFunction) -> Self {
        Self {
            name: name.to_string(),
            mf,
        }
    }
}

/// A linguistic variable: a name, its universe of discourse and its terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The variable's name, e.g. `error`.
    pub name: String,
    /// The universe of discourse `[min, max]` (the centroid integrates over it; inputs
    /// outside it are accepted and evaluated as they are).
    pub range: (f64, f64),
    /// The terms.
    pub terms: Vec<Term>,
    /// For an output: the value given when no rule fires.
    pub default: f64,
}

impl Variable {
    /// A variable with its terms and a default of 0.
    pub fn new(name: &str, range: (f64, f64), terms: Vec<Term>) -> Self {
        Self {
            name: name.to_string(),
            range,
            terms,
            default: 0.0,
        }
    }

    fn validate(&self) -> Result<()> {
        finite("variable range", self.range.0)?;
        finite("variable range", self.range.1)?;
        finite("variable default", self.default)?;
        if self.range.0 >= self.range.1 {
            return Err(Error::Invalid {
                parameter: "variable range",
                message: "min must be below max",
            });
        }
        if self.terms.is_empty() {
            return Err(Error::Empty {
                parameter: "variable terms",
            });
        }
        for t in &self.terms {
            t.mf.validate()?;
        }
        Ok(())
    }

    fn term_index(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name == name)
    }

    fn term_names(&self) -> String {
        self.terms
            .iter()
            .map(|t| t.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// How the aggregated output set becomes a crisp number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Defuzzifier {
    /// Centre of gravity over singleton output terms, Σ a_k·x_k / Σ a_k \[4.43\]
    /// (every output term must be a [`MembershipFunction::Singleton`]).
    #[default]
    WeightedAverage,
    /// Centroid ∫x·A(x)dx / ∫A(x)dx of the aggregated set A over the output range.
    /// Exact (to rounding) for piecewise-linear terms: the range is split wherever a
    /// term's slope changes, an implied set is clipped, or the aggregation switches,
    /// and each piece (a polynomial) is integrated by 5-point Gauss–Legendre; gaussian
    /// terms are integrated numerically on 64 extra pieces (error below 1e-9).
    Centroid,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Is {
        variable: usize,
        term: usize,
        negated: bool,
    },
    And,
    Or,
}

const MAX_DEPTH: usize = 32;

/// One rule: an antecedent over the inputs, one or more consequents, a weight.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    text: String,
    ops: Vec<Op>,
    consequents: Vec<(usize, usize)>,
    weight: f64,
}

impl Rule {
    /// The rule's text.
    pub fn text(&self) -> &str {
        &self.text
    }
    /// The rule's weight in \[0, 1\].
    pub fn weight(&self) -> f64 {
        self.weight
    }
}

/// What the engine did for one input: every rule's firing strength, the crisp
/// outputs, and each output's aggregated set (what a tuner looks at).
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// The membership degree of every input term, per input variable.
    pub input_degrees: Vec<Vec<f64>>,
    /// The firing strength of every rule (after its weight).
    pub firing_strengths: Vec<f64>,
    /// The crisp outputs.
    pub outputs: Vec<f64>,
    /// Per output variable, the aggregated set as (x, μ) points: the singletons and
    /// their activations for [`Defuzzifier::WeightedAverage`], or the set sampled at
    /// 201 points over the range for [`Defuzzifier::Centroid`].
    pub aggregated: Vec<Vec<(f64, f64)>>,
}

/// A fuzzy inference engine.
///
/// ```
/// use dany_core::fuzzy::{Engine, fuzzy_pd};
/// let mut engine = Engine::fuzzy_pd(1.0).unwrap();
/// let mut out = [0.0];
/// engine.evaluate(&[0.3, 0.1], &mut out).unwrap();
/// assert!((out[0] - fuzzy_pd(0.3, 0.1, 1.0)).abs() < 1e-15);
/// ```
#[derive(Debug, Clone)]
pub struct Engine {
    inputs: Vec<Variable>,
    outputs: Vec<Variable>,
    rules: Vec<Rule>,
    /// The AND of antecedents (default Zadeh min \[4.42\]).
    pub conjunction: TNorm,
    /// The OR of antecedents (default max).
    pub disjunction: SNorm,
    /// The implication (default Mamdani min \[4.40\]).
    pub implication: Implication,
    /// How rules with the same output are joined (default max; the chapter uses the
    /// Lukasiewicz OR \[4.41\]).
    pub aggregation: SNorm,
    /// The defuzzifier (default centre of gravity over singletons \[4.43\]).
    pub defuzzifier: Defuzzifier,
    // Scratch, sized at build time.
    degrees: Vec<f64>,
    degree_offsets: Vec<usize>,
    strengths: Vec<f64>,
    activations: Vec<f64>,
    activation_offsets: Vec<usize>,
    knots: Vec<f64>,
    pieces: Vec<f64>,
    splits: Vec<f64>,
}

impl Engine {
    /// An engine with these variables and no rules yet.
    pub fn new(inputs: Vec<Variable>, outputs: Vec<Variable>) -> Result<Self> {
        if inputs.is_empty() {
            return Err(Error::Empty {
                parameter: "inputs",
            });
        }
        if outputs.is_empty() {
            return Err(Error::Empty {
                parameter: "outputs",
            });
        }
        for v in inputs.iter().chain(&outputs) {
            v.validate()?;
        }
        let mut degree_offsets = Vec::with_capacity(inputs.len() + 1);
        let mut n = 0;
        for v in &inputs {
            degree_offsets.push(n);
            n += v.terms.len();
        }
        degree_offsets.push(n);
        let mut activation_offsets = Vec::with_capacity(outputs.len() + 1);
        let mut m = 0;
        for v in &outputs {
            activation_offsets.push(m);
            m += v.terms.len();
        }
        activation_offsets.push(m);
        let mut engine = Self {
            inputs,
            outputs,
            rules: Vec::new(),
            conjunction: TNorm::Minimum,
            disjunction: SNorm::Maximum,
            implication: Implication::Minimum,
            aggregation: SNorm::Maximum,
            defuzzifier: Defuzzifier::WeightedAverage,
            degrees: alloc::vec![0.0; n],
            degree_offsets,
            strengths: Vec::new(),
            activations: alloc::vec![0.0; m],
            activation_offsets,
            knots: Vec::new(),
            pieces: Vec::new(),
            splits: Vec::new(),
        };
        engine.size_scratch();
        Ok(engine)
    }

    /// The chapter's 4-rule controller on scaled inputs `error` = E and `rate` = R
    /// (section 5.5.4): terms en, ep and rn, rp from \[4.39\], output singletons
    /// on = −L, oz = 0, op = L (H = L), Zadeh AND, Mamdani implication, R2 ∪ R3 by
    /// the Lukasiewicz OR, centre of gravity \[4.43\].
    pub fn fuzzy_pd(l: f64) -> Result<Self> {
        positive("l", l)?;
        let ramps = |neg: &str, pos: &str| {
            alloc::vec![
                Term::new(neg, MembershipFunction::RampDown { start: -l, end: l }),
                Term::new(pos, MembershipFunction::RampUp { start: -l, end: l }),
            ]
        };
        let inputs = alloc::vec![
            Variable::new("error", (-l, l), ramps("en", "ep")),
            Variable::new("rate", (-l, l), ramps("rn", "rp")),
        ];
        let output = Variable::new(
            "output",
            (-l, l),
            alloc::vec![
                Term::new("on", MembershipFunction::Singleton { x: -l }),
                Term::new("oz", MembershipFunction::Singleton { x: 0.0 }),
                Term::new("op", MembershipFunction::Singleton { x: l }),
            ],
        );
        let mut engine = Self::new(inputs, alloc::vec![output])?;
        engine.aggregation = SNorm::BoundedSum;
        for rule in [
            "if error is ep and rate is rp then output is op",
            "if error is ep and rate is rn then output is oz",
            "if error is en and rate is rp then output is oz",
            "if error is en and rate is rn then output is on",
        ] {
            engine.add_rule(rule)?;
        }
        Ok(engine)
    }

    /// The input variables.
    pub fn inputs(&self) -> &[Variable] {
        &self.inputs
    }
    /// The output variables.
    pub fn outputs(&self) -> &[Variable] {
        &self.outputs
    }
    /// The rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }

    /// Parses and adds a rule written as text:
    ///
    /// `if <antecedent> then <output> is <term> [and <output> is <term>]… [with <weight>]`
    ///
    /// where the antecedent combines `<input> is [not] <term>` with `and`, `or` (and
    /// binds tighter) and parentheses. An error names the rule, the offending word and
    /// what was expected or which names exist.
    pub fn add_rule(&mut self, text: &str) -> Result<()> {
        let rule = Parser::new(self.rules.len(), text, &self.inputs, &self.outputs).parse()?;
        self.rules.push(rule);
        self.size_scratch();
        Ok(())
    }

    fn size_scratch(&mut self) {
        self.strengths.resize(self.rules.len(), 0.0);
        let consequents: usize = self.rules.iter().map(|r| r.consequents.len()).sum();
        let knots_per_output = self
            .outputs
            .iter()
            .map(|v| v.terms.len() * 4 + 2 + 65)
            .max()
            .unwrap_or(0);
        self.knots
            .reserve(knots_per_output.saturating_sub(self.knots.capacity()));
        let pieces = 2 + consequents;
        self.pieces
            .reserve(pieces.saturating_sub(self.pieces.capacity()));
        let splits = 2 + consequents * consequents + consequents;
        self.splits
            .reserve(splits.saturating_sub(self.splits.capacity()));
    }

    /// Evaluates the rule base: `inputs` in the order of the input variables,
    /// crisp results written to `outputs` in the order of the output variables.
    /// Allocates nothing.
    pub fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        crate::error::same_length("inputs", self.inputs.len(), inputs.len())?;
        crate::error::same_length("outputs", self.outputs.len(), outputs.len())?;
        if self.defuzzifier == Defuzzifier::WeightedAverage {
            for v in &self.outputs {
                if v.terms
                    .iter()
                    .any(|t| !matches!(t.mf, MembershipFunction::Singleton { .. }))
                {
                    return Err(Error::Invalid {
                        parameter: "defuzzifier",
                        message: "WeightedAverage needs singleton output terms; use Centroid",
                    });
                }
            }
        }
        for &x in inputs {
            finite("inputs", x)?;
        }
        self.fire(inputs);
        for (o, out) in outputs.iter_mut().enumerate() {
            *out = self.defuzzify(o);
        }
        Ok(())
    }

    /// Evaluates and reports what happened (allocates; for tuning and plots).
    pub fn explain(&mut self, inputs: &[f64]) -> Result<Explanation> {
        let mut outputs = alloc::vec![0.0; self.outputs.len()];
        self.evaluate(inputs, &mut outputs)?;
        let input_degrees = (0..self.inputs.len())
            .map(|i| self.degrees[self.degree_offsets[i]..self.degree_offsets[i + 1]].to_vec())
            .collect();
        let aggregated = (0..self.outputs.len())
            .map(|o| match self.defuzzifier {
                Defuzzifier::WeightedAverage => self.outputs[o]
                    .terms
                    .iter()
                    .enumerate()
                    .map(|(k, t)| {
                        let MembershipFunction::Singleton { x } = t.mf else {
                            unreachable!()
                        };
                        (x, self.activations[self.activation_offsets[o] + k])
                    })
                    .collect(),
                Defuzzifier::Centroid => {
                    let (lo, hi) = self.outputs[o].range;
                    (0..201)
                        .map(|i| {
                            let x = lo + (hi - lo) * i as f64 / 200.0;
                            (x, self.aggregated_at(o, x))
                        })
                        .collect()
                }
            })
            .collect();
        Ok(Explanation {
            input_degrees,
            firing_strengths: self.strengths.clone(),
            outputs,
            aggregated,
        })
    }

    fn fire(&mut self, inputs: &[f64]) {
        for (i, v) in self.inputs.iter().enumerate() {
            let off = self.degree_offsets[i];
            for (k, t) in v.terms.iter().enumerate() {
                self.degrees[off + k] = t.mf.eval(inputs[i]);
            }
        }
        for a in self.activations.iter_mut() {
            *a = 0.0;
        }
        for (r, rule) in self.rules.iter().enumerate() {
            let mut stack = [0.0f64; MAX_DEPTH];
            let mut top = 0;
            for op in &rule.ops {
                match *op {
                    Op::Is {
                        variable,
                        term,
                        negated,
                    } => {
                        let d = self.degrees[self.degree_offsets[variable] + term];
                        stack[top] = if negated { 1.0 - d } else { d };
                        top += 1;
                    }
                    Op::And => {
                        top -= 1;
                        stack[top - 1] = self.conjunction.apply(stack[top - 1], stack[top]);
                    }
                    Op::Or => {
                        top -= 1;
                        stack[top - 1] = self.disjunction.apply(stack[top - 1], stack[top]);
                    }
                }
            }
            let w = stack[0] * rule.weight;
            self.strengths[r] = w;
            for &(o, t) in &rule.consequents {
                let a = &mut self.activations[self.activation_offsets[o] + t];
                *a = self.aggregation.apply(*a, w);
            }
        }
    }

    /// The aggregated set of output `o` at `x` (after [`fire`](Self::fire)).
    fn aggregated_at(&self, o: usize, x: f64) -> f64 {
        let mut acc = 0.0;
        for (r, rule) in self.rules.iter().enumerate() {
            for &(oo, t) in &rule.consequents {
                if oo == o {
                    let mu = self.outputs[o].terms[t].mf.eval(x);
                    acc = self
                        .aggregation
                        .apply(acc, self.implication.apply(self.strengths[r], mu));
                }
            }
        }
        acc
    }

    fn defuzzify(&mut self, o: usize) -> f64 {
        let var = &self.outputs[o];
        match self.defuzzifier {
            Defuzzifier::WeightedAverage => {
                let (mut num, mut den) = (0.0, 0.0);
                for (k, t) in var.terms.iter().enumerate() {
                    let MembershipFunction::Singleton { x } = t.mf else {
                        continue;
                    };
                    let a = self.activations[self.activation_offsets[o] + k];
                    num += a * x;
                    den += a;
                }
                if den > 0.0 { num / den } else { var.default }
            }
            Defuzzifier::Centroid => self.centroid(o),
        }
    }

    fn centroid(&mut self, o: usize) -> f64 {
        let (lo, hi) = self.outputs[o].range;
        // Elementary pieces: every knot of every term of this output, inside the range.
        let mut knots = core::mem::take(&mut self.knots);
        let mut pieces = core::mem::take(&mut self.pieces);
        let mut splits = core::mem::take(&mut self.splits);
        knots.clear();
        knots.push(lo);
        knots.push(hi);
        let mut smooth = false;
        for t in &self.outputs[o].terms {
            let mut k = [0.0; 4];
            let n = t.mf.knots(&mut k);
            knots.extend(k[..n].iter().copied().filter(|&x| x > lo && x < hi));
            smooth |= !t.mf.is_piecewise_linear();
        }
        if smooth {
            knots.extend((1..64).map(|i| lo + (hi - lo) * i as f64 / 64.0));
        }
        knots.sort_unstable_by(|a, b| a.total_cmp(b));
        knots.dedup();
        let (mut area, mut moment) = (0.0, 0.0);
        for w in knots.windows(2) {
            let (a, b) = (w[0], w[1]);
            // Each membership is linear on [a, b]: split where an implied set is clipped.
            pieces.clear();
            pieces.push(a);
            pieces.push(b);
            if self.implication == Implication::Minimum {
                for (r, rule) in self.rules.iter().enumerate() {
                    for &(oo, t) in &rule.consequents {
                        if oo == o {
                            let mf = &self.outputs[o].terms[t].mf;
                            push_crossing(
                                &mut pieces,
                                a,
                                b,
                                mf.eval(a) - self.strengths[r],
                                mf.eval(b) - self.strengths[r],
                            );
                        }
                    }
                }
            }
            pieces.sort_unstable_by(|x, y| x.total_cmp(y));
            for p in pieces.windows(2) {
                let (c, d) = (p[0], p[1]);
                // Each implied set is linear on [c, d]: split where the aggregation switches.
                splits.clear();
                splits.push(c);
                splits.push(d);
                match self.aggregation {
                    SNorm::Maximum => {
                        for (r1, rule1) in self.rules.iter().enumerate() {
                            for &(o1, t1) in rule1.consequents.iter().filter(|c| c.0 == o) {
                                let _ = o1;
                                let f1c = self.implied(o, t1, r1, c);
                                let f1d = self.implied(o, t1, r1, d);
                                for (r2, rule2) in self.rules.iter().enumerate().skip(r1) {
                                    for &(_, t2) in rule2.consequents.iter().filter(|c| c.0 == o) {
                                        let f2c = self.implied(o, t2, r2, c);
                                        let f2d = self.implied(o, t2, r2, d);
                                        push_crossing(&mut splits, c, d, f1c - f2c, f1d - f2d);
                                    }
                                }
                            }
                        }
                    }
                    SNorm::BoundedSum => {
                        let (mut sc, mut sd) = (0.0, 0.0);
                        for (r, rule) in self.rules.iter().enumerate() {
                            for &(_, t) in rule.consequents.iter().filter(|c| c.0 == o) {
                                sc += self.implied(o, t, r, c);
                                sd += self.implied(o, t, r, d);
                            }
                        }
                        push_crossing(&mut splits, c, d, sc - 1.0, sd - 1.0);
                    }
                    SNorm::ProbabilisticSum => {}
                }
                splits.sort_unstable_by(|x, y| x.total_cmp(y));
                for s in splits.windows(2) {
                    let (g, h) = (s[0], s[1]);
                    let half = 0.5 * (h - g);
                    let mid = 0.5 * (h + g);
                    for (node, weight) in GAUSS_LEGENDRE_5 {
                        let x = mid + half * node;
                        let y = self.aggregated_at(o, x);
                        area += weight * half * y;
                        moment += weight * half * x * y;
                    }
                }
            }
        }
        self.knots = knots;
        self.pieces = pieces;
        self.splits = splits;
        if area > 0.0 {
            moment / area
        } else {
            self.outputs[o].default
        }
    }

    fn implied(&self, o: usize, t: usize, r: usize, x: f64) -> f64 {
        self.implication
            .apply(self.strengths[r], self.outputs[o].terms[t].mf.eval(x))
    }
}

/// Adds the root of the linear function with values `fa` at `a` and `fb` at `b`
/// when it lies strictly inside.
fn push_crossing(points: &mut Vec<f64>, a: f64, b: f64, fa: f64, fb: f64) {
    if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
        let x = a + (b - a) * fa / (fa - fb);
        if x > a && x < b {
            points.push(x);
        }
    }
}

/// 5-point Gauss–Legendre nodes and weights on [−1, 1] (exact to degree 9).
const GAUSS_LEGENDRE_5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The chapter's four rules evaluated through the general engine, on scaled inputs
/// (builds the engine: for many points build [`Engine::fuzzy_pd`] once).
pub fn fuzzy_pd_rules(e: f64, r: f64, l: f64) -> Result<f64> {
    let mut engine = Engine::fuzzy_pd(l)?;
    let mut out = [0.0];
    engine.evaluate(&[e, r], &mut out)?;
    Ok(out[0])
}

struct Parser<'a> {
    rule: usize,
    text: &'a str,
    words: Vec<&'a str>,
    pos: usize,
    inputs: &'a [Variable],
    outputs: &'a [Variable],
    ops: Vec<Op>,
    depth: usize,
    max_depth: usize,
    parens: usize,
}

impl<'a> Parser<'a> {
    fn new(rule: usize, text: &'a str, inputs: &'a [Variable], outputs: &'a [Variable]) -> Self {
        let mut words = Vec::new();
        let mut start = None;
        for (i, ch) in text.char_indices() {
            if ch == '(' || ch == ')' || ch.is_whitespace() {
                if let Some(s) = start.take() {
                    words.push(&text[s..i]);
                }
                if !ch.is_whitespace() {
                    words.push(&text[i..i + 1]);
                }
            } else if start.is_none() {
                start = Some(i);
            }
        }
        if let Some(s) = start {
            words.push(&text[s..]);
        }
        Self {
            rule,
            text,
            words,
            pos: 0,
            inputs,
            outputs,
            ops: Vec::new(),
            depth: 0,
            max_depth: 0,
            parens: 0,
        }
    }

    fn error(&self, message: String) -> Error {
        Error::Rule {
            rule: self.rule,
            text: self.text.to_string(),
            word: self.pos,
            found: self.words.get(self.pos).copied().unwrap_or("").to_string(),
            message,
        }
    }

    fn peek(&self) -> Option<&'a str> {
        self.words.get(self.pos).copied()
    }

    fn is_keyword(&self, kw: &str) -> bool {
        self.peek().is_some_and(|w| w.eq_ignore_ascii_case(kw))
    }

    fn expect(&mut self, kw: &str) -> Result<()> {
        if self.is_keyword(kw) {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.error(format!("expected `{kw}`")))
        }
    }

    fn name(&mut self, what: &str) -> Result<&'a str> {
        match self.peek() {
            Some(w)
                if !["(", ")"].contains(&w)
                    && !KEYWORDS.iter().any(|k| w.eq_ignore_ascii_case(k)) =>
            {
                self.pos += 1;
                Ok(w)
            }
            _ => Err(self.error(format!("expected {what}"))),
        }
    }

    fn push(&mut self, op: Op) {
        match op {
            Op::Is { .. } => {
                self.depth += 1;
                self.max_depth = self.max_depth.max(self.depth);
            }
            Op::And | Op::Or => self.depth -= 1,
        }
        self.ops.push(op);
    }

    fn parse(mut self) -> Result<Rule> {
        if self.words.is_empty() {
            return Err(self.error("empty rule, expected `if`".to_string()));
        }
        self.expect("if")?;
        self.or_expr()?;
        if self.max_depth > MAX_DEPTH {
            return Err(self.error(format!("antecedent nests deeper than {MAX_DEPTH}")));
        }
        self.expect("then")?;
        let mut consequents = Vec::new();
        loop {
            let var_pos = self.pos;
            let var = self.name("an output variable")?;
            let Some(o) = self.outputs.iter().position(|v| v.name == var) else {
                self.pos = var_pos;
                let known = self
                    .outputs
                    .iter()
                    .map(|v| v.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(self.error(format!("unknown output variable (known: {known})")));
            };
            self.expect("is")?;
            let term_pos = self.pos;
            let term = self.name("a term")?;
            let Some(t) = self.outputs[o].term_index(term) else {
                self.pos = term_pos;
                return Err(self.error(format!(
                    "unknown term of `{var}` (known: {})",
                    self.outputs[o].term_names()
                )));
            };
            consequents.push((o, t));
            if self.is_keyword("and") {
                self.pos += 1;
            } else {
                break;
            }
        }
        let mut weight = 1.0;
        if self.is_keyword("with") {
            self.pos += 1;
            let w = self.peek().and_then(|w| w.parse::<f64>().ok());
            match w {
                Some(w) if (0.0..=1.0).contains(&w) => {
                    weight = w;
                    self.pos += 1;
                }
                _ => return Err(self.error("expected a weight in [0, 1]".to_string())),
            }
        }
        if self.pos < self.words.len() {
            return Err(self.error("unexpected word after the end of the rule".to_string()));
        }
        Ok(Rule {
            text: self.text.to_string(),
            ops: self.ops,
            consequents,
            weight,
        })
    }

    fn or_expr(&mut self) -> Result<()> {
        self.and_expr()?;
        while self.is_keyword("or") {
            self.pos += 1;
            self.and_expr()?;
            self.push(Op::Or);
        }
        Ok(())
    }

    fn and_expr(&mut self) -> Result<()> {
        self.atom()?;
        while self.is_keyword("and") {
            self.pos += 1;
            self.atom()?;
            self.push(Op::And);
        }
        Ok(())
    }

    fn atom(&mut self) -> Result<()> {
        if self.peek() == Some("(") {
            // Bounded recursion: parentheses nest at most MAX_DEPTH deep (deeper text
            // would overflow the stack before the evaluation depth is checked).
            self.parens += 1;
            if self.parens > MAX_DEPTH {
                return Err(self.error(format!("parentheses nest deeper than {MAX_DEPTH}")));
            }
            self.pos += 1;
            self.or_expr()?;
            self.parens -= 1;
            return if self.peek() == Some(")") {
                self.pos += 1;
                Ok(())
            } else {
                Err(self.error("expected `)`".to_string()))
            };
        }
        let var_pos = self.pos;
        let var = self.name("an input variable or `(`")?;
        let Some(v) = self.inputs.iter().position(|x| x.name == var) else {
            self.pos = var_pos;
            let known = self
                .inputs
                .iter()
                .map(|v| v.name.as_str())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(self.error(format!("unknown input variable (known: {known})")));
        };
        self.expect("is")?;
        let negated = if self.is_keyword("not") {
            self.pos += 1;
            true
        } else {
            false
        };
        let term_pos = self.pos;
        let term = self.name("a term")?;
        let Some(t) = self.inputs[v].term_index(term) else {
            self.pos = term_pos;
            return Err(self.error(format!(
                "unknown term of `{var}` (known: {})",
                self.inputs[v].term_names()
            )));
        };
        self.push(Op::Is {
            variable: v,
            term: t,
            negated,
        });
        Ok(())
    }
}

const KEYWORDS: [&str; 7] = ["if", "then", "and", "or", "not", "is", "with"];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::closed_form::{fuzzy_pd, fuzzy_pd_rules_direct};

    #[test]
    fn engine_reproduces_the_closed_form() {
        for &l in &[0.5, 1.0, 3.0] {
            let mut engine = Engine::fuzzy_pd(l).unwrap();
            let mut out = [0.0];
            for i in -20..=20 {
                for j in -20..=20 {
                    let (e, r) = (i as f64 * 0.17 * l, j as f64 * 0.13 * l);
                    engine.evaluate(&[e, r], &mut out).unwrap();
                    assert!((out[0] - fuzzy_pd(e, r, l)).abs() < 1e-12 * l);
                    assert!((out[0] - fuzzy_pd_rules_direct(e, r, l).unwrap()).abs() < 1e-12 * l);
                }
            }
        }
    }

    #[test]
    fn explanation_reports_firing_strengths() {
        let mut engine = Engine::fuzzy_pd(1.0).unwrap();
        let ex = engine.explain(&[0.3, 0.1]).unwrap();
        let want = [0.55, 0.45, 0.35, 0.35];
        for (s, w) in ex.firing_strengths.iter().zip(want) {
            assert!((s - w).abs() < 1e-15, "{:?}", ex.firing_strengths);
        }
        // oz joins R2 and R3 by the bounded sum.
        assert!((ex.aggregated[0][1].1 - 0.8).abs() < 1e-15);
        assert_eq!(ex.input_degrees[0].len(), 2);
    }

    fn tri(name: &str, a: f64, b: f64, c: f64) -> Term {
        Term::new(name, MembershipFunction::Triangle { a, b, c })
    }

    fn mamdani() -> Engine {
        let input = Variable::new(
            "x",
            (0.0, 10.0),
            alloc::vec![tri("low", -10.0, 0.0, 10.0), tri("high", 0.0, 10.0, 20.0)],
        );
        let output = Variable::new(
            "y",
            (0.0, 10.0),
            alloc::vec![tri("small", 0.0, 2.0, 4.0), tri("big", 4.0, 7.0, 10.0)],
        );
        let mut e = Engine::new(alloc::vec![input], alloc::vec![output]).unwrap();
        e.defuzzifier = Defuzzifier::Centroid;
        e.add_rule("if x is low then y is small").unwrap();
        e.add_rule("if x is high then y is big").unwrap();
        e
    }

    /// Brute-force midpoint integration, independent of the exact centroid.
    fn brute_centroid(e: &Engine, o: usize) -> f64 {
        let (lo, hi) = e.outputs[o].range;
        let n = 200_000;
        let (mut a, mut m) = (0.0, 0.0);
        for i in 0..n {
            let x = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
            let y = e.aggregated_at(o, x);
            a += y;
            m += x * y;
        }
        m / a
    }

    #[test]
    fn exact_centroid_matches_fine_integration() {
        for imp in [Implication::Minimum, Implication::Product] {
            for agg in [SNorm::Maximum, SNorm::BoundedSum, SNorm::ProbabilisticSum] {
                let mut e = mamdani();
                e.implication = imp;
                e.aggregation = agg;
                for &x in &[0.0, 2.5, 5.0, 7.3, 10.0] {
                    let mut out = [0.0];
                    e.evaluate(&[x], &mut out).unwrap();
                    let want = brute_centroid(&e, 0);
                    assert!(
                        (out[0] - want).abs() < 1e-6,
                        "{imp:?} {agg:?} x={x}: {} vs {want}",
                        out[0]
                    );
                }
            }
        }
    }

    #[test]
    fn centroid_of_a_single_clipped_triangle_by_hand() {
        // x = 0: only "low" fires (degree 1): the set is the full triangle (0,2,4),
        // centroid 2.
        let mut e = mamdani();
        let mut out = [0.0];
        e.evaluate(&[0.0], &mut out).unwrap();
        assert!((out[0] - 2.0).abs() < 1e-12, "{}", out[0]);
    }

    #[test]
    fn rule_syntax_with_or_not_parentheses_and_weight() {
        let mut e = Engine::fuzzy_pd(1.0).unwrap();
        e.add_rule("if (error is ep or rate is not rn) and error is ep then output is op with 0.5")
            .unwrap();
        let ex = e.explain(&[1.0, 1.0]).unwrap();
        assert_eq!(ex.firing_strengths[4], 0.5);
    }

    #[test]
    fn deeply_nested_parentheses_are_an_error_not_a_stack_overflow() {
        let mut e = Engine::fuzzy_pd(1.0).unwrap();
        let open = "(".repeat(100_000);
        let rule = format!("if {open}error is ep then output is op");
        assert!(e.add_rule(&rule).is_err());
        // Within the limit it parses.
        let ok = format!(
            "if {}error is ep{} then output is op",
            "(".repeat(8),
            ")".repeat(8)
        );
        assert!(e.add_rule(&ok).is_ok());
    }

    #[test]
    fn bad_rules_point_at_the_offending_word() {
        let mut e = Engine::fuzzy_pd(1.0).unwrap();
        let err = e.add_rule("if eror is ep then output is op").unwrap_err();
        match &err {
            Error::Rule {
                word,
                found,
                message,
                ..
            } => {
                assert_eq!((*word, found.as_str()), (1, "eror"));
                assert!(message.contains("error, rate"), "{message}");
            }
            other => panic!("{other:?}"),
        }
        let err = e
            .add_rule("if error is big then output is op")
            .unwrap_err()
            .to_string();
        assert!(err.contains("`big`") && err.contains("en, ep"), "{err}");
        let err = e
            .add_rule("if error ep then output is op")
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected `is`"), "{err}");
        let err = e
            .add_rule("if error is ep output is op")
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected `then`"), "{err}");
        assert!(
            e.add_rule("if error is ep then speed is op")
                .unwrap_err()
                .to_string()
                .contains("output variable")
        );
        assert!(
            e.add_rule("if error is ep then output is op with 2")
                .is_err()
        );
        assert!(
            e.add_rule("if (error is ep then output is op")
                .unwrap_err()
                .to_string()
                .contains("`)`")
        );
        assert!(e.add_rule("").is_err());
        assert!(
            e.add_rule("if error is ep then output is op extra")
                .is_err()
        );
    }

    #[test]
    fn evaluate_rejects_bad_inputs() {
        let mut e = Engine::fuzzy_pd(1.0).unwrap();
        let mut out = [0.0];
        assert!(e.evaluate(&[f64::NAN, 0.0], &mut out).is_err());
        assert!(
            e.evaluate(&[0.0], &mut out)
                .unwrap_err()
                .to_string()
                .contains("inputs")
        );
        e.defuzzifier = Defuzzifier::Centroid;
        // singletons have no area: the default is returned, never NaN
        e.evaluate(&[0.5, 0.5], &mut out).unwrap();
        assert_eq!(out[0], 0.0);
        let mut m = mamdani();
        m.defuzzifier = Defuzzifier::WeightedAverage;
        assert!(m.evaluate(&[1.0], &mut out).is_err());
        assert!(Engine::fuzzy_pd(0.0).is_err());
    }
}
