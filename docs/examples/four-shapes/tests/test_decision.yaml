# Net tests of the cascade (SPEC section 10).
# Written by `dsmt-grasp new-net`: every transition fires in some case.
net: ../decision.yaml
binder: dsmt
cases:
  - name: "the total ignorance at hold holds"
    inputs: {"m(Sp|Pa|Cy|Co)": 1.0}
    outcome: hold
    fired: [decision/gate_hold]
  - name: "a certainty of Sp alone decides Sp in D"
    inputs: {"m(Sp)": 1.0}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/pass, decision/D_Sp]
  - name: "a certainty of Pa alone decides Pa in D"
    inputs: {"m(Pa)": 1.0}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/pass, decision/D_Pa]
  - name: "a certainty of Cy alone decides Cy in D"
    inputs: {"m(Cy)": 1.0}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/pass, decision/D_Cy]
  - name: "a certainty of Co alone decides Co in D"
    inputs: {"m(Co)": 1.0}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/pass, decision/D_Co]
  - name: "Sp&(Pa|Cy) decides Sp in sub_p1"
    inputs: {"m(Sp&Pa|Sp&Cy)": 1.0}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/A_Sp_PaCy]
  - name: "Sp&(Pa|Co) decides Sp in sub_p1"
    inputs: {"m(Sp&Pa|Sp&Co)": 1.0}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/A_Sp_PaCo]
  - name: "Sp&(Cy|Co) decides Sp in sub_p1"
    inputs: {"m(Sp&Cy|Sp&Co)": 1.0}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/A_Sp_CyCo]
  - name: "Pa&(Sp|Cy) decides Pa in sub_p1"
    inputs: {"m(Sp&Pa|Pa&Cy)": 1.0}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/A_Pa_SpCy]
  - name: "Pa&(Sp|Co) decides Pa in sub_p1"
    inputs: {"m(Sp&Pa|Pa&Co)": 1.0}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/A_Pa_SpCo]
  - name: "Pa&(Cy|Co) decides Pa in sub_p1"
    inputs: {"m(Pa&Cy|Pa&Co)": 1.0}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/A_Pa_CyCo]
  - name: "Cy&(Sp|Pa) decides Cy in sub_p1"
    inputs: {"m(Sp&Cy|Pa&Cy)": 1.0}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/A_Cy_SpPa]
  - name: "Cy&(Sp|Co) decides Cy in sub_p1"
    inputs: {"m(Sp&Cy|Cy&Co)": 1.0}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/A_Cy_SpCo]
  - name: "Cy&(Pa|Co) decides Cy in sub_p1"
    inputs: {"m(Pa&Cy|Cy&Co)": 1.0}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/A_Cy_PaCo]
  - name: "Co&(Sp|Pa) decides Co in sub_p1"
    inputs: {"m(Sp&Co|Pa&Co)": 1.0}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/A_Co_SpPa]
  - name: "Co&(Sp|Cy) decides Co in sub_p1"
    inputs: {"m(Sp&Co|Cy&Co)": 1.0}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/A_Co_SpCy]
  - name: "Co&(Pa|Cy) decides Co in sub_p1"
    inputs: {"m(Pa&Co|Cy&Co)": 1.0}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/A_Co_PaCy]
  - name: "Sp&Pa with more for Sp decides Sp in sub_p2"
    inputs: {"m(Sp&Pa)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpPa_to_Sp]
  - name: "Sp&Pa with more for Pa decides Pa in sub_p2"
    inputs: {"m(Sp&Pa)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpPa_to_Pa]
  - name: "Sp&Cy with more for Sp decides Sp in sub_p2"
    inputs: {"m(Sp&Cy)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpCy_to_Sp]
  - name: "Sp&Cy with more for Cy decides Cy in sub_p2"
    inputs: {"m(Sp&Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpCy_to_Cy]
  - name: "Sp&Co with more for Sp decides Sp in sub_p2"
    inputs: {"m(Sp&Co)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpCo_to_Sp]
  - name: "Sp&Co with more for Co decides Co in sub_p2"
    inputs: {"m(Sp&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/SpCo_to_Co]
  - name: "Pa&Cy with more for Pa decides Pa in sub_p2"
    inputs: {"m(Pa&Cy)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/PaCy_to_Pa]
  - name: "Pa&Cy with more for Cy decides Cy in sub_p2"
    inputs: {"m(Pa&Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/PaCy_to_Cy]
  - name: "Pa&Co with more for Pa decides Pa in sub_p2"
    inputs: {"m(Pa&Co)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/PaCo_to_Pa]
  - name: "Pa&Co with more for Co decides Co in sub_p2"
    inputs: {"m(Pa&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/PaCo_to_Co]
  - name: "Cy&Co with more for Cy decides Cy in sub_p2"
    inputs: {"m(Cy&Co)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/CyCo_to_Cy]
  - name: "Cy&Co with more for Co decides Co in sub_p2"
    inputs: {"m(Cy&Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/CyCo_to_Co]
  - name: "Sp|Pa with more for Sp decides Sp in sub_p3"
    inputs: {"m(Sp|Pa)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpPa_to_Sp]
  - name: "Sp|Pa with more for Pa decides Pa in sub_p3"
    inputs: {"m(Sp|Pa)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpPa_to_Pa]
  - name: "Sp|Cy with more for Sp decides Sp in sub_p3"
    inputs: {"m(Sp|Cy)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpCy_to_Sp]
  - name: "Sp|Cy with more for Cy decides Cy in sub_p3"
    inputs: {"m(Sp|Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpCy_to_Cy]
  - name: "Sp|Co with more for Sp decides Sp in sub_p3"
    inputs: {"m(Sp|Co)": 0.5, "m(Sp)": 0.3}
    outcome: Sp
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpCo_to_Sp]
  - name: "Sp|Co with more for Co decides Co in sub_p3"
    inputs: {"m(Sp|Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/SpCo_to_Co]
  - name: "Pa|Cy with more for Pa decides Pa in sub_p3"
    inputs: {"m(Pa|Cy)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/PaCy_to_Pa]
  - name: "Pa|Cy with more for Cy decides Cy in sub_p3"
    inputs: {"m(Pa|Cy)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/PaCy_to_Cy]
  - name: "Pa|Co with more for Pa decides Pa in sub_p3"
    inputs: {"m(Pa|Co)": 0.5, "m(Pa)": 0.3}
    outcome: Pa
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/PaCo_to_Pa]
  - name: "Pa|Co with more for Co decides Co in sub_p3"
    inputs: {"m(Pa|Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/PaCo_to_Co]
  - name: "Cy|Co with more for Cy decides Cy in sub_p3"
    inputs: {"m(Cy|Co)": 0.5, "m(Cy)": 0.3}
    outcome: Cy
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/CyCo_to_Cy]
  - name: "Cy|Co with more for Co decides Co in sub_p3"
    inputs: {"m(Cy|Co)": 0.5, "m(Co)": 0.3}
    outcome: Co
    fired: [decision/gate_pass, decision/sub_p1/pass, decision/sub_p2/pass, decision/sub_p3/CyCo_to_Co]
