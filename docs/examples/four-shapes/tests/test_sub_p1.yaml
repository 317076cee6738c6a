# Net tests of sub_p1, partial contradictions.
# Written by `dsmt-grasp new-net`: every transition fires in some case.
net: ../sub_p1.yaml
binder: dsmt
cases:
  - name: "Sp&(Pa|Cy) is the largest and reaches t_A -> Sp"
    inputs: {"m(Sp&Pa|Sp&Cy)": 0.5}
    outcome: Sp
    fired: [sub_p1/A_Sp_PaCy]
  - name: "Sp&(Pa|Co) is the largest and reaches t_A -> Sp"
    inputs: {"m(Sp&Pa|Sp&Co)": 0.5}
    outcome: Sp
    fired: [sub_p1/A_Sp_PaCo]
  - name: "Sp&(Cy|Co) is the largest and reaches t_A -> Sp"
    inputs: {"m(Sp&Cy|Sp&Co)": 0.5}
    outcome: Sp
    fired: [sub_p1/A_Sp_CyCo]
  - name: "Pa&(Sp|Cy) is the largest and reaches t_A -> Pa"
    inputs: {"m(Sp&Pa|Pa&Cy)": 0.5}
    outcome: Pa
    fired: [sub_p1/A_Pa_SpCy]
  - name: "Pa&(Sp|Co) is the largest and reaches t_A -> Pa"
    inputs: {"m(Sp&Pa|Pa&Co)": 0.5}
    outcome: Pa
    fired: [sub_p1/A_Pa_SpCo]
  - name: "Pa&(Cy|Co) is the largest and reaches t_A -> Pa"
    inputs: {"m(Pa&Cy|Pa&Co)": 0.5}
    outcome: Pa
    fired: [sub_p1/A_Pa_CyCo]
  - name: "Cy&(Sp|Pa) is the largest and reaches t_A -> Cy"
    inputs: {"m(Sp&Cy|Pa&Cy)": 0.5}
    outcome: Cy
    fired: [sub_p1/A_Cy_SpPa]
  - name: "Cy&(Sp|Co) is the largest and reaches t_A -> Cy"
    inputs: {"m(Sp&Cy|Cy&Co)": 0.5}
    outcome: Cy
    fired: [sub_p1/A_Cy_SpCo]
  - name: "Cy&(Pa|Co) is the largest and reaches t_A -> Cy"
    inputs: {"m(Pa&Cy|Cy&Co)": 0.5}
    outcome: Cy
    fired: [sub_p1/A_Cy_PaCo]
  - name: "Co&(Sp|Pa) is the largest and reaches t_A -> Co"
    inputs: {"m(Sp&Co|Pa&Co)": 0.5}
    outcome: Co
    fired: [sub_p1/A_Co_SpPa]
  - name: "Co&(Sp|Cy) is the largest and reaches t_A -> Co"
    inputs: {"m(Sp&Co|Cy&Co)": 0.5}
    outcome: Co
    fired: [sub_p1/A_Co_SpCy]
  - name: "Co&(Pa|Cy) is the largest and reaches t_A -> Co"
    inputs: {"m(Pa&Co|Cy&Co)": 0.5}
    outcome: Co
    fired: [sub_p1/A_Co_PaCy]
  - name: "nothing reaches t_A: pass on"
    inputs: {}
    outcome: pass
    fired: [sub_p1/pass]
