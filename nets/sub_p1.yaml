# Written by `dsmt-grasp new-net` from the frame 'shapes' (Sp, Pa, Cy); SPEC section 10.
# Edit the frame file and write the nets again rather than editing them by hand.
net: sub_p1
doc: >-
  Stage 1 of the cascade, partial contradictions (paper Figure 5; SPEC section 10, sub_p1). k =
  argmax of A = (Sp&(Pa|Cy), Pa&(Sp|Cy), Cy&(Sp|Pa)), the first in this order within eps of the
  maximum; when A_k >= t_A the object is the hypothesis of k, otherwise the token passes on to
  sub_p2.
ports: {in: [enter], out: [Sp, Pa, Cy, pass]}
params:
  t_A: {default: 0.3, min: 0, max: 1, doc: "sub_p1 threshold on the largest partial contradiction"}
  eps: {default: 1.0e-12, min: 0, max: 0.01, doc: "values within eps are equal (SPEC section 5)"}
reads:
  a_Sp: m(Sp&(Pa|Cy))  # partial contradictions A
  a_Pa: m(Pa&(Sp|Cy))
  a_Cy: m(Cy&(Sp|Pa))
places:
  enter: {doc: "the token arrives here from the gate"}
  Sp: {doc: "decided sphere"}
  Pa: {doc: "decided parallelepiped"}
  Cy: {doc: "decided cylinder"}
  pass: {doc: "no partial contradiction reaches t_A; go on to sub_p2"}
transitions:
  - id: A_Sp
    stage: sub_p1
    doc: "Sp&(Pa|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Sp]
    guard: argmax(eps, a_Sp, a_Pa, a_Cy) == 0 and a_Sp >= t_A - eps
  - id: A_Pa
    stage: sub_p1
    doc: "Pa&(Sp|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Pa]
    guard: argmax(eps, a_Sp, a_Pa, a_Cy) == 1 and a_Pa >= t_A - eps
  - id: A_Cy
    stage: sub_p1
    doc: "Cy&(Sp|Pa) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Cy]
    guard: argmax(eps, a_Sp, a_Pa, a_Cy) == 2 and a_Cy >= t_A - eps
  - id: pass
    doc: "No decider is enabled (the largest partial contradiction is below t_A); pass on."
    in: [enter]
    out: [pass]
    priority: 1
