# Written by `dsmt-grasp new-net` from the frame 'four-shapes' (Sp, Pa, Cy, Co); SPEC section 10.
# Edit the frame file and write the nets again rather than editing them by hand.
net: sub_p2
doc: >-
  Stage 2 of the cascade, contradictions between two certainties (paper Figure 6; SPEC section
  10, sub_p2). (x, y) = argmax of B = (Sp&Pa, Sp&Cy, Sp&Co, Pa&Cy, Pa&Co, Cy&Co), the first in
  this order within eps of the maximum; when it reaches t_B, x wins when s(x) > s(y), s(z) =
  m(z) plus the uncertainties z shares with the other hypotheses; otherwise y (a tie goes to the
  second, as in the paper's "otherwise"). Otherwise the token passes on to sub_p3.
ports: {in: [enter], out: [Sp, Pa, Cy, Co, pass]}
params:
  t_B: {default: 0.3, min: 0, max: 1, doc: "sub_p2 threshold on the largest contradiction"}
  eps: {default: 1.0e-12, min: 0, max: 0.01, doc: "values within eps are equal (SPEC section 5)"}
reads:
  b_SpPa: m(Sp&Pa)  # contradictions B
  b_SpCy: m(Sp&Cy)
  b_SpCo: m(Sp&Co)
  b_PaCy: m(Pa&Cy)
  b_PaCo: m(Pa&Co)
  b_CyCo: m(Cy&Co)
  d_Sp: m(Sp)       # certainties D
  d_Pa: m(Pa)
  d_Cy: m(Cy)
  d_Co: m(Co)
  c_SpPa: m(Sp|Pa)  # uncertainties C
  c_SpCy: m(Sp|Cy)
  c_SpCo: m(Sp|Co)
  c_PaCy: m(Pa|Cy)
  c_PaCo: m(Pa|Co)
  c_CyCo: m(Cy|Co)
places:
  enter: {doc: "the token arrives here from sub_p1"}
  Sp: {doc: "decided sphere"}
  Pa: {doc: "decided parallelepiped"}
  Cy: {doc: "decided cylinder"}
  Co: {doc: "decided cone"}
  pass: {doc: "no contradiction reaches t_B; go on to sub_p3"}
transitions:
  - id: SpPa_to_Sp
    stage: sub_p2
    doc: "Sp&Pa is the largest contradiction and reaches t_B; Sp has more support than Pa."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 0 and b_SpPa >= t_B - eps
      and d_Sp + c_SpCy + c_SpCo > d_Pa + c_PaCy + c_PaCo + eps
  - id: SpPa_to_Pa
    stage: sub_p2
    doc: "Sp&Pa is the largest contradiction and reaches t_B; Sp has no more support than Pa."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 0 and b_SpPa >= t_B - eps
      and d_Sp + c_SpCy + c_SpCo <= d_Pa + c_PaCy + c_PaCo + eps
  - id: SpCy_to_Sp
    stage: sub_p2
    doc: "Sp&Cy is the largest contradiction and reaches t_B; Sp has more support than Cy."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 1 and b_SpCy >= t_B - eps
      and d_Sp + c_SpPa + c_SpCo > d_Cy + c_PaCy + c_CyCo + eps
  - id: SpCy_to_Cy
    stage: sub_p2
    doc: "Sp&Cy is the largest contradiction and reaches t_B; Sp has no more support than Cy."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 1 and b_SpCy >= t_B - eps
      and d_Sp + c_SpPa + c_SpCo <= d_Cy + c_PaCy + c_CyCo + eps
  - id: SpCo_to_Sp
    stage: sub_p2
    doc: "Sp&Co is the largest contradiction and reaches t_B; Sp has more support than Co."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 2 and b_SpCo >= t_B - eps
      and d_Sp + c_SpPa + c_SpCy > d_Co + c_PaCo + c_CyCo + eps
  - id: SpCo_to_Co
    stage: sub_p2
    doc: "Sp&Co is the largest contradiction and reaches t_B; Sp has no more support than Co."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 2 and b_SpCo >= t_B - eps
      and d_Sp + c_SpPa + c_SpCy <= d_Co + c_PaCo + c_CyCo + eps
  - id: PaCy_to_Pa
    stage: sub_p2
    doc: "Pa&Cy is the largest contradiction and reaches t_B; Pa has more support than Cy."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 3 and b_PaCy >= t_B - eps
      and d_Pa + c_SpPa + c_PaCo > d_Cy + c_SpCy + c_CyCo + eps
  - id: PaCy_to_Cy
    stage: sub_p2
    doc: "Pa&Cy is the largest contradiction and reaches t_B; Pa has no more support than Cy."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 3 and b_PaCy >= t_B - eps
      and d_Pa + c_SpPa + c_PaCo <= d_Cy + c_SpCy + c_CyCo + eps
  - id: PaCo_to_Pa
    stage: sub_p2
    doc: "Pa&Co is the largest contradiction and reaches t_B; Pa has more support than Co."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 4 and b_PaCo >= t_B - eps
      and d_Pa + c_SpPa + c_PaCy > d_Co + c_SpCo + c_CyCo + eps
  - id: PaCo_to_Co
    stage: sub_p2
    doc: "Pa&Co is the largest contradiction and reaches t_B; Pa has no more support than Co."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 4 and b_PaCo >= t_B - eps
      and d_Pa + c_SpPa + c_PaCy <= d_Co + c_SpCo + c_CyCo + eps
  - id: CyCo_to_Cy
    stage: sub_p2
    doc: "Cy&Co is the largest contradiction and reaches t_B; Cy has more support than Co."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 5 and b_CyCo >= t_B - eps
      and d_Cy + c_SpCy + c_PaCy > d_Co + c_SpCo + c_PaCo + eps
  - id: CyCo_to_Co
    stage: sub_p2
    doc: "Cy&Co is the largest contradiction and reaches t_B; Cy has no more support than Co."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, b_SpPa, b_SpCy, b_SpCo, b_PaCy, b_PaCo, b_CyCo) == 5 and b_CyCo >= t_B - eps
      and d_Cy + c_SpCy + c_PaCy <= d_Co + c_SpCo + c_PaCo + eps
  - id: pass
    doc: "No decider is enabled (the largest contradiction is below t_B); pass on."
    in: [enter]
    out: [pass]
    priority: 1
