within WheelGround.Tyres;
model GroundContact "Unilateral vertical spring-damper between a wheel and horizontal ground"
  parameter WheelGround.Units.SI.Length r "undeformed tyre radius";
  parameter WheelGround.Units.SI.Position y_ground "height of the ground";
  parameter WheelGround.Units.SI.TranslationalSpringConstant k "vertical tyre stiffness";
  parameter WheelGround.Units.SI.TranslationalDampingConstant d "vertical tyre damping";
  WheelGround.Interfaces.Frame_a frame_a "wheel centre";
  WheelGround.Units.SI.Length delta "penetration of the undeformed tyre into the ground";
  WheelGround.Units.SI.Velocity delta_dot "der(delta)";
  Boolean contact "the tyre penetrates the ground";
  WheelGround.Units.SI.Force F_ground "vertical force of the ground on the wheel";
  WheelGround.Units.SI.Energy E_spring "elastic energy of the vertical tyre spring";
  WheelGround.Units.SI.Power P_damper "power dissipated by the vertical tyre damper";
equation
  delta = y_ground + r - frame_a.y;
  delta_dot = der(delta);
  contact = delta > 0;
  F_ground = if contact then k * delta + d * delta_dot else 0;
  E_spring = if contact then 0.5 * k * delta ^ 2 else 0;
  P_damper = if contact then d * delta_dot ^ 2 else 0;
  frame_a.fx = 0;
  frame_a.fy = -F_ground;
  frame_a.t = 0;
  annotation (Documentation(info = "<html>
<p>Vertical tyre-ground force <code>k delta + d der(delta)</code> while the undeformed tyre
penetrates the ground (<code>delta &gt; 0</code>), zero otherwise: the contact of Wilhelm et al.
(2007), Sec. III, with the sign of the switching condition corrected (the paper's text has it
reversed). As in the paper the contact is decided by penetration alone, so the damper can make
the force slightly tensile just before lift-off. The ground carries no tangential force: at the
step the wheel is driven by the corner.</p>
</html>"));
end GroundContact;
