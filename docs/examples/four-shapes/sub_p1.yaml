# Written by `dsmt-grasp new-net` from the frame 'four-shapes' (Sp, Pa, Cy, Co); SPEC section 10.
# Edit the frame file and write the nets again rather than editing them by hand.
net: sub_p1
doc: >-
  Stage 1 of the cascade, partial contradictions (paper Figure 5; SPEC section 10, sub_p1). k =
  argmax of A = (Sp&(Pa|Cy), Sp&(Pa|Co), Sp&(Cy|Co), Pa&(Sp|Cy), Pa&(Sp|Co), Pa&(Cy|Co),
  Cy&(Sp|Pa), Cy&(Sp|Co), Cy&(Pa|Co), Co&(Sp|Pa), Co&(Sp|Cy), Co&(Pa|Cy)), the first in this
  order within eps of the maximum; when A_k >= t_A the object is the hypothesis of k, otherwise
  the token passes on to sub_p2.
ports: {in: [enter], out: [Sp, Pa, Cy, Co, pass]}
params:
  t_A: {default: 0.3, min: 0, max: 1, doc: "sub_p1 threshold on the largest partial contradiction"}
  eps: {default: 1.0e-12, min: 0, max: 0.01, doc: "values within eps are equal (SPEC section 5)"}
reads:
  a_Sp_PaCy: m(Sp&(Pa|Cy))  # partial contradictions A
  a_Sp_PaCo: m(Sp&(Pa|Co))
  a_Sp_CyCo: m(Sp&(Cy|Co))
  a_Pa_SpCy: m(Pa&(Sp|Cy))
  a_Pa_SpCo: m(Pa&(Sp|Co))
  a_Pa_CyCo: m(Pa&(Cy|Co))
  a_Cy_SpPa: m(Cy&(Sp|Pa))
  a_Cy_SpCo: m(Cy&(Sp|Co))
  a_Cy_PaCo: m(Cy&(Pa|Co))
  a_Co_SpPa: m(Co&(Sp|Pa))
  a_Co_SpCy: m(Co&(Sp|Cy))
  a_Co_PaCy: m(Co&(Pa|Cy))
places:
  enter: {doc: "the token arrives here from the gate"}
  Sp: {doc: "decided sphere"}
  Pa: {doc: "decided parallelepiped"}
  Cy: {doc: "decided cylinder"}
  Co: {doc: "decided cone"}
  pass: {doc: "no partial contradiction reaches t_A; go on to sub_p2"}
transitions:
  - id: A_Sp_PaCy
    stage: sub_p1
    doc: "Sp&(Pa|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 0 and a_Sp_PaCy >= t_A - eps
  - id: A_Sp_PaCo
    stage: sub_p1
    doc: "Sp&(Pa|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 1 and a_Sp_PaCo >= t_A - eps
  - id: A_Sp_CyCo
    stage: sub_p1
    doc: "Sp&(Cy|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Sp]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 2 and a_Sp_CyCo >= t_A - eps
  - id: A_Pa_SpCy
    stage: sub_p1
    doc: "Pa&(Sp|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 3 and a_Pa_SpCy >= t_A - eps
  - id: A_Pa_SpCo
    stage: sub_p1
    doc: "Pa&(Sp|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 4 and a_Pa_SpCo >= t_A - eps
  - id: A_Pa_CyCo
    stage: sub_p1
    doc: "Pa&(Cy|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Pa]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 5 and a_Pa_CyCo >= t_A - eps
  - id: A_Cy_SpPa
    stage: sub_p1
    doc: "Cy&(Sp|Pa) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 6 and a_Cy_SpPa >= t_A - eps
  - id: A_Cy_SpCo
    stage: sub_p1
    doc: "Cy&(Sp|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 7 and a_Cy_SpCo >= t_A - eps
  - id: A_Cy_PaCo
    stage: sub_p1
    doc: "Cy&(Pa|Co) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Cy]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 8 and a_Cy_PaCo >= t_A - eps
  - id: A_Co_SpPa
    stage: sub_p1
    doc: "Co&(Sp|Pa) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 9 and a_Co_SpPa >= t_A - eps
  - id: A_Co_SpCy
    stage: sub_p1
    doc: "Co&(Sp|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 10 and a_Co_SpCy >= t_A - eps
  - id: A_Co_PaCy
    stage: sub_p1
    doc: "Co&(Pa|Cy) is the largest partial contradiction (the first in order) and reaches t_A."
    in: [enter]
    out: [Co]
    guard: >-
      argmax(eps, a_Sp_PaCy, a_Sp_PaCo, a_Sp_CyCo, a_Pa_SpCy, a_Pa_SpCo, a_Pa_CyCo, a_Cy_SpPa,
      a_Cy_SpCo, a_Cy_PaCo, a_Co_SpPa, a_Co_SpCy, a_Co_PaCy) == 11 and a_Co_PaCy >= t_A - eps
  - id: pass
    doc: "No decider is enabled (the largest partial contradiction is below t_A); pass on."
    in: [enter]
    out: [pass]
    priority: 1
