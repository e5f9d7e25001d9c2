within;
package WheelGround "Planar wheel-ground interaction of wheeled mobile robots"
  annotation (
    version = "0.1.0",
    Documentation(info = "<html>
<p>A small acausal library for the planar mechanics of wheeled mobile robots meeting the ground.
It rebuilds the simulation model of Wilhelm et al. (2007), <i>step climbing with deformable
wheels</i>, from standard Modelica: rigid bodies in gravity, revolute and prismatic joints closing
a kinematic loop, a radial spring-damper tyre pinned at the step corner and a unilateral vertical
spring-damper between the tyre and the lower ground, driven by a torque between wheel and cart.</p>
<p>The library needs no other library: the SI types it uses are defined in
<a href=\"modelica://WheelGround.Units.SI\">Units.SI</a> with the names of
<code>Modelica.Units.SI</code>.</p>
<ul>
<li><a href=\"modelica://WheelGround.Interfaces\">Interfaces</a>: the planar frame connector;</li>
<li><a href=\"modelica://WheelGround.Parts\">Parts</a>: fixed frame, fixed translation, body;</li>
<li><a href=\"modelica://WheelGround.Joints\">Joints</a>: revolute and prismatic joints;</li>
<li><a href=\"modelica://WheelGround.Forces\">Forces</a>: line spring-damper;</li>
<li><a href=\"modelica://WheelGround.Tyres\">Tyres</a>: corner crank and ground contact of an elastic tyre;</li>
<li><a href=\"modelica://WheelGround.Sources\">Sources</a>: drive torques between two frames;</li>
<li><a href=\"modelica://WheelGround.Examples\">Examples</a>: component checks and the step-climbing cart.</li>
</ul>
<p>Sign conventions follow the Modelica PlanarMechanics library: the flow variables of a frame are
the cut forces and torque acting <i>on</i> the component at that frame, resolved in the world
frame; angles are counter-clockwise positive.</p>
</html>"));
end WheelGround;
