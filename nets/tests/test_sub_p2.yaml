# Net tests of sub_p2, contradictions between two certainties (paper Figure 6; SPEC section 5).
# Every argmax case, each side of each inner comparison (a tie, exact or within eps, goes to
# the second shape), the argmax tie-breaks, t_B exactly met and missed, the pass-on case.
# Each case's masses are one mass assignment: they sum to at most 1 (absent elements count 0).
net: ../sub_p2.yaml
binder: dsmt
cases:
  # Sp&Pa: Sp if m(Sp)+m(Sp|Cy) > m(Pa)+m(Pa|Cy) else Pa
  - name: Sp&Pa largest; Sp has more support (0.2+0.1 > 0.1+0.1) -> Sp
    inputs: {m(Sp&Pa): 0.4, m(Sp&Cy): 0.1, m(Sp): 0.2, m(Sp|Cy): 0.1, m(Pa): 0.1, m(Pa|Cy): 0.1}
    outcome: Sp
    fired: [sub_p2/SpPa_to_Sp]
  - name: Sp&Pa largest; Pa has more support (0.1+0.1 < 0.1+0.2) -> Pa
    inputs: {m(Sp&Pa): 0.4, m(Sp): 0.1, m(Sp|Cy): 0.1, m(Pa): 0.1, m(Pa|Cy): 0.2}
    outcome: Pa
    fired: [sub_p2/SpPa_to_Pa]
  - name: Sp&Pa largest; equal support goes to Pa
    inputs: {m(Sp&Pa): 0.4, m(Sp): 0.15, m(Sp|Cy): 0.05, m(Pa): 0.05, m(Pa|Cy): 0.15}
    outcome: Pa
    fired: [sub_p2/SpPa_to_Pa]
  - name: Sp&Pa largest; Sp ahead by less than eps is a tie and goes to Pa
    inputs: {m(Sp&Pa): 0.4, m(Sp): 0.1000000000005, m(Pa): 0.1}
    outcome: Pa
    fired: [sub_p2/SpPa_to_Pa]
  - name: Sp&Pa largest; Sp ahead by 1e-9 (beyond eps) -> Sp
    inputs: {m(Sp&Pa): 0.4, m(Sp): 0.100000001, m(Pa): 0.1}
    outcome: Sp
    fired: [sub_p2/SpPa_to_Sp]
  # Sp&Cy: Sp if m(Sp)+m(Sp|Pa) > m(Cy)+m(Pa|Cy) else Cy
  - name: Sp&Cy largest; Sp has more support -> Sp
    inputs: {m(Sp&Cy): 0.4, m(Pa&Cy): 0.1, m(Sp): 0.1, m(Sp|Pa): 0.15, m(Cy): 0.1, m(Pa|Cy): 0.1}
    outcome: Sp
    fired: [sub_p2/SpCy_to_Sp]
  - name: Sp&Cy largest; Cy has more support -> Cy
    inputs: {m(Sp&Cy): 0.4, m(Sp): 0.1, m(Sp|Pa): 0.05, m(Cy): 0.1, m(Pa|Cy): 0.1}
    outcome: Cy
    fired: [sub_p2/SpCy_to_Cy]
  - name: Sp&Cy largest; equal support goes to Cy
    inputs: {m(Sp&Cy): 0.4, m(Sp): 0.1, m(Cy): 0.1}
    outcome: Cy
    fired: [sub_p2/SpCy_to_Cy]
  # Pa&Cy: Cy if m(Cy)+m(Sp|Cy) > m(Pa)+m(Sp|Pa) else Pa
  - name: Pa&Cy largest; Cy has more support -> Cy
    inputs: {m(Sp&Cy): 0.1, m(Pa&Cy): 0.4, m(Cy): 0.1, m(Sp|Cy): 0.15, m(Pa): 0.1, m(Sp|Pa): 0.1}
    outcome: Cy
    fired: [sub_p2/PaCy_to_Cy]
  - name: Pa&Cy largest; Pa has more support -> Pa
    inputs: {m(Pa&Cy): 0.4, m(Cy): 0.1, m(Sp|Cy): 0.05, m(Pa): 0.1, m(Sp|Pa): 0.1}
    outcome: Pa
    fired: [sub_p2/PaCy_to_Pa]
  - name: Pa&Cy largest; equal support goes to Pa
    inputs: {m(Pa&Cy): 0.4, m(Cy): 0.2, m(Pa): 0.2}
    outcome: Pa
    fired: [sub_p2/PaCy_to_Pa]
  # argmax ties: the first in the order Sp&Pa, Sp&Cy, Pa&Cy (the outcome shows which branch ran)
  - name: an exact tie of Sp&Pa and Sp&Cy goes to Sp&Pa (the tie m(Sp) = m(Pa) = 0 gives Pa, not Cy)
    inputs: {m(Sp&Pa): 0.35, m(Sp&Cy): 0.35, m(Cy): 0.2}
    outcome: Pa
    fired: [sub_p2/SpPa_to_Pa]
  - name: an exact tie of Sp&Cy and Pa&Cy goes to Sp&Cy (m(Sp|Pa) = 0.2 then gives Sp, not Pa)
    inputs: {m(Sp&Cy): 0.35, m(Pa&Cy): 0.35, m(Sp|Pa): 0.2}
    outcome: Sp
    fired: [sub_p2/SpCy_to_Sp]
  - name: a tie of Sp&Pa and Pa&Cy within eps goes to Sp&Pa
    inputs: {m(Sp&Pa): 0.35, m(Pa&Cy): 0.3500000000005, m(Sp): 0.2}
    outcome: Sp
    fired: [sub_p2/SpPa_to_Sp]
  - name: Pa&Cy larger than Sp&Pa by 1e-9 (beyond eps) wins the argmax
    inputs: {m(Sp&Pa): 0.35, m(Pa&Cy): 0.350000001, m(Sp): 0.2}
    outcome: Pa
    fired: [sub_p2/PaCy_to_Pa]
  # the threshold t_B
  - name: a contradiction exactly at t_B decides
    inputs: {m(Sp&Cy): 0.3, m(Sp): 0.2}
    outcome: Sp
    fired: [sub_p2/SpCy_to_Sp]
  - name: the largest contradiction just below t_B passes on
    inputs: {m(Sp&Pa): 0.29, m(Sp&Cy): 0.2, m(Pa&Cy): 0.1, m(Sp): 0.4}
    outcome: pass
    fired: [sub_p2/pass]
  - name: no contradiction at all passes on
    inputs: {m(Sp): 0.5, m(Sp|Pa): 0.5}
    outcome: pass
    fired: [sub_p2/pass]
  - name: a lower t_B given as a param makes a small contradiction decide
    inputs: {m(Pa&Cy): 0.2, m(Cy): 0.3}
    params: {t_B: 0.15}
    outcome: Cy
    fired: [sub_p2/PaCy_to_Cy]
