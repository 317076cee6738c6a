# The shipped frame (SPEC sections 1, 5 and 10): the hypotheses the decision nets decide
# between, in frame order, each with its shape name and the grasp the hand prepares (paper
# Sections 2 and 5), and the tasks of the paper's Table 1, each overriding some grasps.
# `dsmt-grasp new-net --frame nets/frame.yaml --out DIR` writes the shipped nets from it.
frame: shapes
doc: >-
  Power grasps touch the object with the phalanges and the palm (spherical for spheres,
  cylindrical for long objects); precision grasps touch it with the finger tips only
  (prismatic pinch for parallelepipeds). Paper Section 2, Table 1.
hypotheses:
  - {id: Sp, name: sphere, grasp: {type: spherical, family: power}}
  - {id: Pa, name: parallelepiped, grasp: {type: prismatic, family: precision}}
  - {id: Cy, name: cylinder, grasp: {type: cylindrical, family: power}}
# A pair (x, y): on a tie in sub_p2 and sub_p3 the second, y, wins (SPEC section 5).
pairs: [[Sp, Pa], [Sp, Cy], [Cy, Pa]]
tasks:                           # paper Table 1: a task overrides the grasps it names
  transport:                     # bottles, pens and cutlery, small objects
    Sp: {type: spherical, family: power}
    Pa: {type: prismatic, family: precision}
    Cy: {type: cylindrical, family: power}
  pour:                          # bottles and mugs from the side; cups by the handle
    Cy: {type: cylindrical, family: power}
    Pa: {type: lateral, family: power}
  receive:                       # plates and trays handed over by a person
    Pa: {type: lateral, family: power}
  rotation:                      # round switches and bottle caps
    Sp: {type: circular, family: precision}
    Cy: {type: lateral, family: power}
  open:                          # door handles
    Cy: {type: hook, family: power}
