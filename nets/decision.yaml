# Written by `dsmt-grasp new-net` from the frame 'shapes' (Sp, Pa, Cy); SPEC section 10.
# Edit the frame file and write the nets again rather than editing them by hand.
net: decision
doc: >-
  The grasp decision cascade (paper Figure 4; SPEC sections 5 and 10) for the frame {Sp, Pa,
  Cy}. The gate holds when the total ignorance m(Sp|Pa|Cy) reaches `hold` (too uncertain: the
  hand keeps its previous decision); otherwise the token goes through sub_p1 (partial
  contradictions, Figure 5), sub_p2 (contradictions, Figure 6) and sub_p3 (uncertainties, Figure
  7); each stage that does not decide passes it on, and the certainty stage D decides by argmax
  of the singletons. All masses are the fused ones. Params form one namespace with the
  sub-nets'.
params:
  hold: {default: 0.25, min: 0, max: 1, doc: "gate: hold when m(Sp|Pa|Cy) >= hold"}
  t_A: {default: 0.3, min: 0, max: 1, doc: "sub_p1 threshold on the largest partial contradiction"}
  t_B: {default: 0.3, min: 0, max: 1, doc: "sub_p2 threshold on the largest contradiction"}
  t_C: {default: 0.3, min: 0, max: 1, doc: "sub_p3 threshold on the largest uncertainty (strict)"}
  eps: {default: 1.0e-12, min: 0, max: 0.01, doc: "values within eps are equal (SPEC section 5)"}
reads:
  theta: m(Sp|Pa|Cy)  # total ignorance
  d_Sp: m(Sp)         # certainties D
  d_Pa: m(Pa)
  d_Cy: m(Cy)
places:
  start: {tokens: 1, doc: one token per decision}
  p1: {doc: entry of sub_p1}
  p2: {doc: entry of sub_p2}
  p3: {doc: entry of sub_p3}
  pD: {doc: entry of the certainty stage D}
  hold: {outcome: hold, doc: too uncertain; keep the previous decision}
  Sp: {outcome: Sp, doc: "sphere"}
  Pa: {outcome: Pa, doc: "parallelepiped"}
  Cy: {outcome: Cy, doc: "cylinder"}
transitions:
  - id: gate_hold
    stage: gate
    doc: "The total ignorance reaches the hold threshold; do not decide."
    in: [start]
    out: [hold]
    guard: theta >= hold - eps
  - id: gate_pass
    doc: "The total ignorance is below the hold threshold; go on to the cascade."
    in: [start]
    out: [p1]
    guard: theta < hold - eps
  - id: sub_p1
    doc: "Partial contradictions (paper Figure 5)."
    subnet: sub_p1
    bind: {enter: p1, Sp: Sp, Pa: Pa, Cy: Cy, pass: p2}
  - id: sub_p2
    doc: "Contradictions between two certainties (paper Figure 6)."
    subnet: sub_p2
    bind: {enter: p2, Sp: Sp, Pa: Pa, Cy: Cy, pass: p3}
  - id: sub_p3
    doc: "Uncertainties between two certainties (paper Figure 7)."
    subnet: sub_p3
    bind: {enter: p3, Sp: Sp, Pa: Pa, Cy: Cy, pass: pD}
  - id: D_Sp
    stage: D
    doc: "m(Sp) is the largest certainty (first in order)."
    in: [pD]
    out: [Sp]
    guard: argmax(eps, d_Sp, d_Pa, d_Cy) == 0
  - id: D_Pa
    stage: D
    doc: "m(Pa) is the largest certainty, the first in order."
    in: [pD]
    out: [Pa]
    guard: argmax(eps, d_Sp, d_Pa, d_Cy) == 1
  - id: D_Cy
    stage: D
    doc: "m(Cy) is the largest certainty, the first in order."
    in: [pD]
    out: [Cy]
    guard: argmax(eps, d_Sp, d_Pa, d_Cy) == 2
