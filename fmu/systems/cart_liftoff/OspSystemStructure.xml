<?xml version="1.0" encoding="utf-8"?>
<!-- Two FMUs in one co-simulation (DNV's libcosim / the Open Simulation Platform): the
     step-climbing cart plant and the lift-off torque controller, the closed loop of
     `pysim cosim` (pysim/app/cosim.py), on a 1 ms fixed step.  The sources are the FMUs that
     `make fmu` writes into fmu/build/.  Run: libcosimpy's CosimExecution.from_osp_config_file
     on this folder, or `cosim run fmu/systems/cart_liftoff -d 8` with the cosim command-line tool. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.001</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="cart" source="../../build/StepClimbingCart_fmi2.fmu" stepSize="0.001">
            <InitialValues>
                <InitialValue variable="h"><Real value="0.016"/></InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="controller" source="../../build/LiftOffController_fmi2.fmu" stepSize="0.001">
            <InitialValues>
                <InitialValue variable="T0"><Real value="0.73"/></InitialValue>
                <InitialValue variable="rate"><Real value="2.0"/></InitialValue>
                <InitialValue variable="t_on"><Real value="3.0"/></InitialValue>
                <InitialValue variable="margin"><Real value="0.1"/></InitialValue>
                <InitialValue variable="T_max"><Real value="10.0"/></InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <VariableConnection>
            <Variable simulator="cart" name="contact"/>
            <Variable simulator="controller" name="contact"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="controller" name="T"/>
            <Variable simulator="cart" name="T"/>
        </VariableConnection>
    </Connections>
</OspSystemStructure>
