# Written by `dsmt-grasp new-net` from the frame 'shapes' (Sp, Pa, Cy); SPEC section 10.
# Edit the frame file and write the nets again rather than editing them by hand.
net: sub_p3
doc: >-
  Stage 3 of the cascade, uncertainties between two certainties (paper Figure 7; SPEC section
  10, sub_p3). (x, y) = argmax of C = (Sp|Pa, Sp|Cy, Pa|Cy), the first in this order within eps
  of the maximum; when it exceeds t_C, x wins when m(x) > m(y); otherwise y (a tie goes to the
  second, as in the paper's "otherwise"). Otherwise the token passes on to the certainty stage
  D.
ports: {in: [enter], out: [Sp, Pa, Cy, pass]}
params:
  t_C: {default: 0.3, min: 0, max: 1, doc: "sub_p3 threshold on the largest uncertainty (strict)"}
  eps: {default: 1.0e-12, min: 0, max: 0.01, doc: "values within eps are equal (SPEC section 5)"}
reads:
  c_SpPa: m(Sp|Pa)  # uncertainties C
  c_SpCy: m(Sp|Cy)
  c_PaCy: m(Pa|Cy)
  d_Sp: m(Sp)       # certainties D
  d_Pa: m(Pa)
  d_Cy: m(Cy)
places:
  enter: {doc: "the token arrives here from sub_p2"}
  Sp: {doc: "decided sphere"}
  Pa: {doc: "decided parallelepiped"}
  Cy: {doc: "decided cylinder"}
  pass: {doc: "no uncertainty exceeds t_C; go on to the certainty stage D"}
transitions:
  - id: SpPa_to_Sp
    stage: sub_p3
    doc: "Sp|Pa is the largest uncertainty and exceeds t_C; Sp has more certainty than Pa."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 0 and c_SpPa > t_C + eps
      and d_Sp > d_Pa + eps
  - id: SpPa_to_Pa
    stage: sub_p3
    doc: "Sp|Pa is the largest uncertainty and exceeds t_C; Sp has no more certainty than Pa."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 0 and c_SpPa > t_C + eps
      and d_Sp <= d_Pa + eps
  - id: SpCy_to_Sp
    stage: sub_p3
    doc: "Sp|Cy is the largest uncertainty and exceeds t_C; Sp has more certainty than Cy."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 1 and c_SpCy > t_C + eps
      and d_Sp > d_Cy + eps
  - id: SpCy_to_Cy
    stage: sub_p3
    doc: "Sp|Cy is the largest uncertainty and exceeds t_C; Sp has no more certainty than Cy."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 1 and c_SpCy > t_C + eps
      and d_Sp <= d_Cy + eps
  - id: PaCy_to_Cy
    stage: sub_p3
    doc: "Pa|Cy is the largest uncertainty and exceeds t_C; Cy has more certainty than Pa."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 2 and c_PaCy > t_C + eps
      and d_Cy > d_Pa + eps
  - id: PaCy_to_Pa
    stage: sub_p3
    doc: "Pa|Cy is the largest uncertainty and exceeds t_C; Cy has no more certainty than Pa."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, c_SpPa, c_SpCy, c_PaCy) == 2 and c_PaCy > t_C + eps
      and d_Cy <= d_Pa + eps
  - id: pass
    doc: "No decider is enabled (the largest uncertainty is not above t_C); pass on."
    in: [enter]
    out: [pass]
    priority: 1
