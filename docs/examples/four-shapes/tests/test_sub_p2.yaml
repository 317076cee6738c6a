# Net tests of sub_p2, contradictions.
# Written by `dsmt-grasp new-net`: every transition fires in some case.
net: ../sub_p2.yaml
binder: dsmt
cases:
  - name: "Sp&Pa with more for Sp -> Sp"
    inputs: {"m(Sp&Pa)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [sub_p2/SpPa_to_Sp]
  - name: "Sp&Pa with more for Pa -> Pa"
    inputs: {"m(Sp&Pa)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [sub_p2/SpPa_to_Pa]
  - name: "Sp&Cy with more for Sp -> Sp"
    inputs: {"m(Sp&Cy)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [sub_p2/SpCy_to_Sp]
  - name: "Sp&Cy with more for Cy -> Cy"
    inputs: {"m(Sp&Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [sub_p2/SpCy_to_Cy]
  - name: "Sp&Co with more for Sp -> Sp"
    inputs: {"m(Sp&Co)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [sub_p2/SpCo_to_Sp]
  - name: "Sp&Co with more for Co -> Co"
    inputs: {"m(Sp&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [sub_p2/SpCo_to_Co]
  - name: "Pa&Cy with more for Pa -> Pa"
    inputs: {"m(Pa&Cy)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [sub_p2/PaCy_to_Pa]
  - name: "Pa&Cy with more for Cy -> Cy"
    inputs: {"m(Pa&Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [sub_p2/PaCy_to_Cy]
  - name: "Pa&Co with more for Pa -> Pa"
    inputs: {"m(Pa&Co)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [sub_p2/PaCo_to_Pa]
  - name: "Pa&Co with more for Co -> Co"
    inputs: {"m(Pa&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [sub_p2/PaCo_to_Co]
  - name: "Cy&Co with more for Cy -> Cy"
    inputs: {"m(Cy&Co)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [sub_p2/CyCo_to_Cy]
  - name: "Cy&Co with more for Co -> Co"
    inputs: {"m(Cy&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [sub_p2/CyCo_to_Co]
  - name: "nothing reaches the threshold: pass on"
    inputs: {}
    outcome: pass
    fired: [sub_p2/pass]
