# A frame of four shapes (SPEC section 10): the paper's three and a cone, grasped like a
# cylinder from the side but closed with the finger tips near its apex. `dsmt-grasp new-net
# --frame docs/examples/four-shapes/frame.yaml --out docs/examples/four-shapes` writes the
# cascade beside this file (a test keeps the shipped copy equal).
frame: four-shapes
doc: The paper's sphere, parallelepiped and cylinder, and a cone.
hypotheses:
  - {id: Sp, name: sphere, grasp: {type: spherical, family: power}}
  - {id: Pa, name: parallelepiped, grasp: {type: prismatic, family: precision}}
  - {id: Cy, name: cylinder, grasp: {type: cylindrical, family: power}}
  - {id: Co, name: cone, grasp: {type: lateral, family: power}}
tasks:
  pour:
    Cy: {type: cylindrical, family: power}
    Co: {type: cylindrical, family: power}
  rotation:
    Sp: {type: circular, family: precision}
    Co: {type: circular, family: precision}
